/* pbvr-make-mesh: writes the synthetic mesh (Testing/Synthetic) of n^3 cubes,
 * 6 n^3 tetrahedra, as a .pvtu of PIECES .vtu files, one z-slab each, made
 * and written one at a time (memory: one piece). Raw appended binary, no
 * compression, 64-bit ids: the files read as fast as the disk allows.
 *
 *   pbvr-make-mesh OUT.pvtu CUBES_PER_AXIS PIECES [marschner-lobb|distance]
 *
 * The point array is "scalar" (Float32). 10, 50 and 100 million tets are
 * n = 119, 203 and 256 (10.1, 50.2 and 100.7 M); the files take about
 * 43 bytes per tet.
 */
extern "C"
{
#include "pbvr_synthetic.h"
}

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace
{
std::string BaseName(const std::string& path)
{
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/* One piece as a vtkUnstructuredGrid over the generator's arrays (no copy of
 * the points, values and connectivity). */
bool WritePiece(const pbvr_synthetic& m, const std::string& path)
{
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetArray(m.points, static_cast<vtkIdType>(3 * m.npoints), 1);
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  vtkNew<vtkFloatArray> scalar;
  scalar->SetName("scalar");
  scalar->SetArray(m.scalars, static_cast<vtkIdType>(m.npoints), 1);
  vtkNew<vtkTypeInt64Array> connectivity;
  static_assert(sizeof(vtkTypeInt64) == sizeof(int64_t), "64-bit ids");
  connectivity->SetArray(reinterpret_cast<vtkTypeInt64*>(m.tets),
    static_cast<vtkIdType>(4 * m.ncells), 1);
  vtkNew<vtkTypeInt64Array> offsets;
  offsets->SetNumberOfTuples(static_cast<vtkIdType>(m.ncells + 1));
  for (size_t c = 0; c <= m.ncells; ++c)
    offsets->SetValue(static_cast<vtkIdType>(c), static_cast<vtkTypeInt64>(4 * c));
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfTuples(static_cast<vtkIdType>(m.ncells));
  std::memset(types->GetPointer(0), VTK_TETRA, m.ncells);
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(types, cells);
  grid->GetPointData()->SetScalars(scalar);

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(path.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToNone();
  writer->SetHeaderTypeToUInt64();
  writer->SetIdTypeToInt64();
  return writer->Write() == 1;
}
}

int main(int argc, char** argv)
{
  if (argc < 4 || argc > 5)
  {
    std::fprintf(stderr, "usage: pbvr-make-mesh OUT.pvtu CUBES_PER_AXIS PIECES [marschner-lobb|distance]\n");
    return 2;
  }
  const std::string out = argv[1];
  const int n = std::atoi(argv[2]), pieces = std::atoi(argv[3]);
  const pbvr_field field =
    argc == 5 && !std::strcmp(argv[4], "distance") ? PBVR_FIELD_DISTANCE : PBVR_FIELD_MARSCHNER_LOBB;
  if (argc == 5 && field == PBVR_FIELD_MARSCHNER_LOBB && std::strcmp(argv[4], "marschner-lobb"))
  {
    std::fprintf(stderr, "pbvr-make-mesh: unknown field '%s'\n", argv[4]);
    return 2;
  }
  if (out.size() < 6 || out.compare(out.size() - 5, 5, ".pvtu") != 0 || n < 1 || pieces < 1 ||
    pieces > n)
  {
    std::fprintf(stderr, "pbvr-make-mesh: need OUT.pvtu, CUBES_PER_AXIS >= 1, 1 <= PIECES <= CUBES_PER_AXIS\n");
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::string stem = out.substr(0, out.size() - 5);
  std::string pvtu = "<?xml version=\"1.0\"?>\n"
                     "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                     "header_type=\"UInt64\">\n"
                     "  <PUnstructuredGrid GhostLevel=\"0\">\n"
                     "    <PPointData Scalars=\"scalar\">\n"
                     "      <PDataArray type=\"Float32\" Name=\"scalar\"/>\n"
                     "    </PPointData>\n"
                     "    <PPoints>\n"
                     "      <PDataArray type=\"Float32\" NumberOfComponents=\"3\"/>\n"
                     "    </PPoints>\n";
  size_t cells = 0;
  for (int p = 0; p < pieces; ++p)
  {
    const int k0 = static_cast<int>(static_cast<long long>(n) * p / pieces);
    const int k1 = static_cast<int>(static_cast<long long>(n) * (p + 1) / pieces);
    pbvr_synthetic m;
    if (pbvr_synthetic_make_slab(&m, n, k0, k1, field) != 0)
    {
      std::fprintf(stderr, "pbvr-make-mesh: out of memory for piece %d\n", p);
      return 1;
    }
    const std::string piece = stem + "_" + std::to_string(p) + ".vtu";
    const bool ok = WritePiece(m, piece);
    cells += m.ncells;
    pbvr_synthetic_free(&m);
    if (!ok)
    {
      std::fprintf(stderr, "pbvr-make-mesh: cannot write %s\n", piece.c_str());
      return 1;
    }
    pvtu += "    <Piece Source=\"" + BaseName(piece) + "\"/>\n";
  }
  pvtu += "  </PUnstructuredGrid>\n</VTKFile>\n";
  FILE* f = std::fopen(out.c_str(), "w");
  if (!f || std::fputs(pvtu.c_str(), f) < 0 || std::fclose(f) != 0)
  {
    std::fprintf(stderr, "pbvr-make-mesh: cannot write %s\n", out.c_str());
    return 1;
  }
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu tets in %d pieces, written in %.1f s\n", out.c_str(), cells, pieces, seconds);
  return 0;
}

#include "pbvr_bench_input.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

extern "C" int pbvr_bench_read(
  const char* path, const char* array, pbvr_bench_mesh* mesh, char* err, int errlen)
{
  std::memset(mesh, 0, sizeof(*mesh));
  std::string name(path);
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (name.size() > 4 && name.compare(name.size() - 4, 4, ".vtk") == 0)
  {
    vtkNew<vtkUnstructuredGridReader> reader;
    reader->SetFileName(path);
    reader->ReadAllScalarsOn();
    reader->ReadAllVectorsOn();
    reader->Update();
    grid = reader->GetOutput();
  }
  else
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    if (!reader->CanReadFile(path))
    {
      std::snprintf(err, errlen, "%s is not a VTK XML unstructured grid", path);
      return -1;
    }
    reader->SetFileName(path);
    reader->Update();
    grid = reader->GetOutput();
  }
  if (!grid || grid->GetNumberOfPoints() == 0)
  {
    std::snprintf(err, errlen, "%s: no points read", path);
    return -1;
  }
  vtkPointData* pd = grid->GetPointData();
  vtkDataArray* values = nullptr;
  if (array && *array)
    values = pd->GetArray(array);
  else
    values = pd->GetScalars() ? pd->GetScalars() : pd->GetArray(0);
  if (!values)
  {
    std::snprintf(err, errlen, "%s: no point array %s", path, (array && *array) ? array : "at all");
    return -1;
  }
  vtkIdType np = grid->GetNumberOfPoints();
  mesh->npoints = static_cast<size_t>(np);
  mesh->points = static_cast<double*>(std::malloc(sizeof(double) * 3 * mesh->npoints));
  mesh->scalars = static_cast<double*>(std::malloc(sizeof(double) * mesh->npoints));
  vtkIdType ncells = grid->GetNumberOfCells();
  mesh->tets = static_cast<int64_t*>(std::malloc(sizeof(int64_t) * 4 * (ncells ? ncells : 1)));
  if (!mesh->points || !mesh->scalars || !mesh->tets)
  {
    pbvr_bench_mesh_free(mesh);
    std::snprintf(err, errlen, "out of memory");
    return -1;
  }
  int nc = values->GetNumberOfComponents();
  for (vtkIdType i = 0; i < np; ++i)
  {
    grid->GetPoint(i, mesh->points + 3 * i);
    double v = 0.0;
    if (nc == 1)
      v = values->GetComponent(i, 0);
    else
    {
      for (int c = 0; c < nc; ++c)
        v += values->GetComponent(i, c) * values->GetComponent(i, c);
      v = std::sqrt(v);
    }
    mesh->scalars[i] = v;
  }
  auto it = vtk::TakeSmartPointer(grid->GetCells()->NewIterator());
  vtkIdType c = 0;
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    if (grid->GetCellType(c) != VTK_TETRA || n != 4)
    {
      ++mesh->skipped;
      continue;
    }
    for (int k = 0; k < 4; ++k)
      mesh->tets[4 * mesh->ncells + k] = ids[k];
    ++mesh->ncells;
  }
  return 0;
}

extern "C" void pbvr_bench_mesh_free(pbvr_bench_mesh* mesh)
{
  std::free(mesh->points);
  std::free(mesh->scalars);
  std::free(mesh->tets);
  std::memset(mesh, 0, sizeof(*mesh));
}

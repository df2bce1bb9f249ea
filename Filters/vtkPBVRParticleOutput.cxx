#include "vtkPBVRParticleOutput.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationInformationVectorKey.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPBVRColorTable.h"
#include "vtkPBVRParticleFields.h"
#include "vtkPBVRScenePlan.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

extern "C"
{
#include "pbvr_colors.h"
}

#include <algorithm>

namespace fields = vtkPBVRParticleFields;

namespace
{
/* An array with the value ranges it will be told once it is in the output
 * (attaching may rename it). */
struct Known
{
  vtkDataArray* Array;
  double Range[6], Norm[2];
};

/* Tells a finished array its value ranges the way vtkDataArray caches them
 * (per component, finite or not, and of the tuples' lengths if it has
 * several components): GetRange and ParaView's data information then read
 * them instead of scanning the array. Any later change of the array drops
 * them (vtkDataArray::Modified). */
void SetKnownRanges(const Known& k)
{
  vtkDataArray* a = k.Array;
  vtkInformation* info = a->GetInformation();
  const int nc = a->GetNumberOfComponents();
  for (vtkInformationInformationVectorKey* key :
    { vtkAbstractArray::PER_COMPONENT(), vtkAbstractArray::PER_FINITE_COMPONENT() })
  {
    vtkNew<vtkInformationVector> perComponent;
    perComponent->SetNumberOfInformationObjects(nc);
    for (int c = 0; c < nc; ++c)
      perComponent->GetInformationObject(c)->Set(vtkDataArray::COMPONENT_RANGE(), k.Range + 2 * c, 2);
    info->Set(key, perComponent);
  }
  if (nc > 1)
  {
    info->Set(vtkDataArray::L2_NORM_RANGE(), k.Norm, 2);
    info->Set(vtkDataArray::L2_NORM_FINITE_RANGE(), k.Norm, 2);
  }
}

/* A float array that takes over the core's `data` (n tuples of nc). */
vtkSmartPointer<vtkFloatArray> Take(float*& data, size_t n, int nc, int threads, Known& known)
{
  auto a = vtkSmartPointer<vtkFloatArray>::New();
  a->SetNumberOfComponents(nc);
  known.Array = a;
  if (nc == 3)
    pbvr_vec3_ranges(data, n, threads, known.Range, known.Norm);
  else
    pbvr_scalar_range(data, n, threads, known.Range);
  a->SetArray(data, static_cast<vtkIdType>(nc * n), 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
  data = nullptr;
  return a;
}

/* Each particle's pass (taken from the core) and its range: the first and
 * last pass with particles. */
vtkSmartPointer<vtkUnsignedShortArray> PassOfParticle(pbvr_particles& parts, int R, int K,
  const std::vector<vtkIdType>& offsets, Known& known)
{
  auto pass = vtkSmartPointer<vtkUnsignedShortArray>::New();
  pass->SetName(fields::Pass);
  pass->SetArray(parts.pass, static_cast<vtkIdType>(parts.count), 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
  parts.pass = nullptr;
  double range[2] = { R - 1.0, 0.0 };
  for (int k = 0; k < K * R; ++k)
    if (offsets[k + 1] > offsets[k])
    {
      range[0] = std::min(range[0], k % R + 0.0);
      range[1] = std::max(range[1], k % R + 0.0);
    }
  if (parts.count == 0)
    range[0] = 0.0;
  known = { pass, { range[0], range[1] }, { 0.0, 0.0 } };
  return pass;
}

/* Each particle's level, from the offsets. */
vtkSmartPointer<vtkUnsignedCharArray> LevelOfParticle(
  size_t n, int R, int K, const std::vector<vtkIdType>& offsets, Known& known)
{
  auto level = vtkSmartPointer<vtkUnsignedCharArray>::New();
  level->SetName(fields::Level);
  level->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (int k = 0; k < K; ++k)
    std::fill(level->GetPointer(offsets[k * R]), level->GetPointer(0) + offsets[(k + 1) * R],
      static_cast<unsigned char>(k));
  known = { level, { 0.0, K - 1.0 }, { 0.0, 0.0 } };
  return level;
}

void AddDoubles(vtkFieldData* fd, const char* name, const double* v, vtkIdType count)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(count);
  std::copy(v, v + count, a->GetPointer(0));
  fd->AddArray(a);
}

void AddInt(vtkFieldData* fd, const char* name, int value)
{
  vtkNew<vtkIntArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}
}

std::vector<vtkIdType> vtkPBVRPackParticles(
  pbvr_particles& parts, const vtkPBVRScenePlan& plan, bool mapColors, int threads, vtkPolyData* out)
{
  const int R = plan.RepeatLevel, K = plan.Levels();
  const size_t n = parts.count;
  std::vector<vtkIdType> offsets(static_cast<size_t>(K) * R + 1, 0);
  for (size_t r = 0; r < offsets.size(); ++r)
    offsets[r] = static_cast<vtkIdType>(parts.pass_offsets[r]);
  std::vector<Known> known(2);
  known.reserve(6);
  vtkSmartPointer<vtkFloatArray> xyz = Take(parts.xyz, n, 3, threads, known[0]);
  vtkSmartPointer<vtkFloatArray> scalar = Take(parts.scalar, n, 1, threads, known[1]);
  scalar->SetName(plan.ArrayName.c_str()); /* each particle's value, coloured at draw time */
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  out->SetPoints(points);
  vtkPointData* pd = out->GetPointData();
  pd->SetScalars(scalar);
  if (mapColors)
  {
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetName(fields::Colors);
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(static_cast<vtkIdType>(n));
    known.push_back({ rgb, {}, {} });
    pbvr_map_colors(scalar->GetPointer(0), n, plan.Colors.data(), vtkPBVRColorTable::Size,
      plan.ColorRange[0], plan.ColorRange[1], rgb->GetPointer(0), threads, known.back().Range,
      known.back().Norm);
    pd->AddArray(rgb);
  }
  if (plan.Distributed)
  {
    known.emplace_back();
    pd->AddArray(PassOfParticle(parts, R, K, offsets, known.back()));
  }
  if (plan.Distributed && plan.Sized)
  {
    known.emplace_back();
    pd->AddArray(LevelOfParticle(n, R, K, offsets, known.back()));
  }
  if (parts.normal)
  {
    known.emplace_back();
    vtkSmartPointer<vtkFloatArray> normals = Take(parts.normal, n, 3, threads, known.back());
    normals->SetName(fields::Normals);
    pd->SetNormals(normals);
  }
  pbvr_particles_free(&parts);
  for (const Known& k : known)
    SetKnownRanges(k);
  return offsets;
}

void vtkPBVRRecordParticles(const vtkPBVRScenePlan& plan, const vtkPBVRBlockRecord& record,
  const std::vector<vtkIdType>& offsets, vtkPolyData* out)
{
  vtkFieldData* fd = out->GetFieldData();
  vtkNew<vtkStringArray> method;
  method->SetName(fields::Method);
  method->InsertNextValue(record.Method);
  fd->AddArray(method);
  std::vector<double> sides; /* the levels' sides, coarsest first */
  for (int k = 0; k < plan.Levels(); ++k)
    sides.push_back(plan.LevelSide(k));
  AddDoubles(fd, fields::ParticleSide, sides.data(), 1);
  if (plan.Sized)
    AddDoubles(fd, fields::LevelSides, sides.data(), plan.Levels());
  const pbvr_stats& stats = record.Stats;
  const double cellCounts[3] = { static_cast<double>(record.Tets),
    static_cast<double>(stats.cells_culled), static_cast<double>(stats.cells_outside_view) };
  AddDoubles(fd, fields::CellCounts, cellCounts, 3);
  AddDoubles(fd, fields::UnitDistance, &plan.UnitDistance, 1);
  const double scalarRange[2] = { plan.Table.range_min, plan.Table.range_max };
  AddDoubles(fd, fields::ScalarRange, scalarRange, 2);
  AddDoubles(fd, fields::DensityKnots, plan.Table.s, plan.Table.n);
  AddDoubles(fd, fields::DensityValues, plan.Table.rho, plan.Table.n);
  AddDoubles(fd, fields::ExpectedCount, &stats.estimate, 1);
  const double generated = static_cast<double>(out->GetNumberOfPoints());
  AddDoubles(fd, fields::GeneratedCount, &generated, 1);
  AddDoubles(fd, fields::Delta, &record.Delta, 1);
  AddDoubles(fd, fields::Seconds, record.Seconds, 3);
  AddInt(fd, fields::RepeatLevel, plan.RepeatLevel);
  AddInt(fd, fields::RequestedRepeatLevel, record.RequestedRepeatLevel);
  AddInt(fd, fields::MeshReused, record.MeshReused ? 1 : 0); /* the mesh as the last execution converted it */
  AddInt(fd, fields::MeshStructureKept, record.MeshStructureKept ? 1 : 0); /* its tets, points, index kept */
  AddInt(fd, fields::BudgetCount, plan.BudgetCount);
  AddInt(fd, fields::Seed, record.Seed);
  AddInt(fd, fields::PregeneratedParticles, record.PregeneratedParticles);
  vtkNew<vtkIdTypeArray> passes;
  passes->SetName(fields::PassOffsets);
  passes->SetNumberOfTuples(static_cast<vtkIdType>(offsets.size()));
  std::copy(offsets.begin(), offsets.end(), passes->GetPointer(0));
  fd->AddArray(passes);
}

#include "vtkPBVRGather.h"
#include "vtkPBVRParticleFields.h"
#include "vtkPBVRLeaves.h"

#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include <algorithm>
#include <vector>

namespace fields = vtkPBVRParticleFields;

namespace
{
/* Every rank's particles (points, the scalars, Colors, Normals and PBVRPass where every
 * rank that has particles has them) on every rank, in rank order: raw
 * arrays moved with MPI all-gathers. ParaView's own delivery to all ranks
 * marshals the data through the legacy VTK format and took 12.5 s for
 * 3.4 M particles on 2 ranks here. Collective: every rank calls it. */
template <typename ArrayT, typename ValueT>
bool GatherArray(vtkMultiProcessController* c, const std::vector<vtkPolyData*>& leaves,
  const char* name, int nc, vtkIdType local, const std::vector<vtkIdType>& counts,
  vtkPolyData* out)
{
  /* Does every rank with particles have the array? */
  int mine = 1;
  for (vtkPolyData* leaf : leaves)
  {
    vtkDataArray* a = name ? leaf->GetPointData()->GetArray(name) : leaf->GetPoints() ? leaf->GetPoints()->GetData() : nullptr;
    if (leaf->GetNumberOfPoints() > 0 && (!ArrayT::SafeDownCast(a) || a->GetNumberOfComponents() != nc))
      mine = 0;
  }
  int all = 0;
  c->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
  if (!all)
    return false;
  std::vector<ValueT> send(static_cast<size_t>(local) * nc);
  size_t at = 0;
  for (vtkPolyData* leaf : leaves)
  {
    const vtkIdType n = leaf->GetNumberOfPoints();
    if (n == 0)
      continue;
    vtkDataArray* a = name ? leaf->GetPointData()->GetArray(name) : leaf->GetPoints()->GetData();
    const ValueT* v = ArrayT::SafeDownCast(a)->GetPointer(0);
    std::copy(v, v + n * nc, send.data() + at);
    at += static_cast<size_t>(n) * nc;
  }
  const int np = c->GetNumberOfProcesses();
  std::vector<vtkIdType> lengths(np), offsets(np);
  vtkIdType total = 0;
  for (int r = 0; r < np; ++r)
  {
    lengths[r] = counts[r] * nc;
    offsets[r] = total;
    total += lengths[r];
  }
  vtkNew<ArrayT> gathered;
  gathered->SetNumberOfComponents(nc);
  gathered->SetNumberOfTuples(total / nc);
  c->AllGatherV(send.data(), gathered->GetPointer(0), local * nc, lengths.data(), offsets.data());
  if (!name)
  {
    vtkNew<vtkPoints> points;
    points->SetData(gathered);
    out->SetPoints(points);
    return true;
  }
  gathered->SetName(name);
  out->GetPointData()->AddArray(gathered);
  return true;
}

}

vtkSmartPointer<vtkPolyData> vtkPBVRGatherParticles(
  vtkMultiProcessController* c, vtkDataObject* input, const char* scalars)
{
  const std::vector<vtkPolyData*> leaves = vtkPBVRLeaves<vtkPolyData>(input);
  vtkIdType local = 0;
  for (vtkPolyData* leaf : leaves)
    local += leaf->GetNumberOfPoints();
  std::vector<vtkIdType> counts(c->GetNumberOfProcesses());
  c->AllGather(&local, counts.data(), 1);
  auto out = vtkSmartPointer<vtkPolyData>::New();
  if (!GatherArray<vtkFloatArray, float>(c, leaves, nullptr, 3, local, counts, out))
    return out; /* some rank's particles have no float points: nothing to draw */
  if (scalars && *scalars &&
    GatherArray<vtkFloatArray, float>(c, leaves, scalars, 1, local, counts, out))
    out->GetPointData()->SetActiveScalars(scalars);
  GatherArray<vtkUnsignedCharArray, unsigned char>(c, leaves, fields::Colors, 3, local, counts, out);
  if (GatherArray<vtkFloatArray, float>(c, leaves, fields::Normals, 3, local, counts, out))
    out->GetPointData()->SetActiveNormals(fields::Normals);
  GatherArray<vtkUnsignedShortArray, unsigned short>(c, leaves, fields::Pass, 1, local, counts, out);
  GatherArray<vtkUnsignedCharArray, unsigned char>(c, leaves, fields::Level, 1, local, counts, out);
  /* What the mapper reads of the filter's record: the particle side, R and
   * the levels' sides (particles sized for a camera, at most 64), the same
   * on every rank that has particles (the largest over ranks). */
  constexpr int MaxLevels = 64;
  double mine[3 + MaxLevels], all[3 + MaxLevels];
  std::fill(mine, mine + 3 + MaxLevels, -1.0);
  for (vtkPolyData* leaf : leaves)
  {
    const double side = fields::Value(leaf, fields::ParticleSide, -1.0);
    const double R = fields::Value(leaf, fields::RepeatLevel, -1.0);
    if (leaf->GetNumberOfPoints() > 0 && side != -1.0 && R != -1.0)
    {
      const std::vector<double> levels = fields::Values(leaf, fields::LevelSides);
      const size_t K = std::min<size_t>(levels.size(), MaxLevels);
      mine[0] = side;
      mine[1] = R;
      mine[2] = static_cast<double>(K);
      std::copy(levels.begin(), levels.begin() + K, mine + 3);
      break;
    }
  }
  c->AllReduce(mine, all, 3 + MaxLevels, vtkCommunicator::MAX_OP);
  if (all[2] > 0.0)
  {
    vtkNew<vtkDoubleArray> levels;
    levels->SetName(fields::LevelSides);
    for (int k = 0; k < static_cast<int>(all[2]); ++k)
      levels->InsertNextValue(all[3 + k]);
    out->GetFieldData()->AddArray(levels);
  }
  if (all[0] > 0.0 && all[1] >= 1.0)
  {
    vtkNew<vtkDoubleArray> side;
    side->SetName(fields::ParticleSide);
    side->InsertNextValue(all[0]);
    out->GetFieldData()->AddArray(side);
    vtkNew<vtkIntArray> R;
    R->SetName(fields::RepeatLevel);
    R->InsertNextValue(static_cast<int>(all[1]));
    out->GetFieldData()->AddArray(R);
  }
  return out;
}

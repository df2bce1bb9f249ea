#include "vtkPBVRParticleBlocks.h"
#include "vtkPBVRLeaves.h"
#include "vtkPBVRParticleFields.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include <algorithm>

namespace
{
namespace Fields = vtkPBVRParticleFields;

/* Bucket offsets (K R + 1: by level, then pass) from the field data;
 * without them, one pass of all points. */
std::vector<int64_t> BucketOffsets(vtkPolyData* pd, size_t K)
{
  vtkIdTypeArray* a = Fields::PassOffsetsOf(pd);
  vtkIdType n = pd->GetNumberOfPoints();
  const vtkIdType m = a ? a->GetNumberOfTuples() : 0;
  if (m >= 2 && (m - 1) % static_cast<vtkIdType>(K) == 0 && a->GetValue(m - 1) == n)
    return std::vector<int64_t>(a->GetPointer(0), a->GetPointer(0) + m);
  return { 0, n };
}

/* The order that sorts the particles by level and pass, when they are not
 * (ParaView appended several ranks' outputs) but carry their pass
 * (Fields::Pass) and level (Fields::Level, else 0): a counting sort; offsets
 * become the sorted K R + 1 offsets. Empty: in order. */
std::vector<vtkIdType> BucketOrder(vtkPolyData* pd, size_t K, std::vector<int64_t>& offsets)
{
  auto pass = vtkUnsignedShortArray::SafeDownCast(pd->GetPointData()->GetArray(Fields::Pass));
  auto level = vtkUnsignedCharArray::SafeDownCast(pd->GetPointData()->GetArray(Fields::Level));
  vtkIdType n = pd->GetNumberOfPoints();
  if (!pass || pass->GetNumberOfTuples() != n)
    return {};
  if (level && level->GetNumberOfTuples() != n)
    level = nullptr;
  int R = Fields::RepeatLevelOf(pd, 0);
  const unsigned short* p = pass->GetPointer(0);
  const unsigned char* lv = level ? level->GetPointer(0) : nullptr;
  for (vtkIdType i = 0; i < n; i++)
    R = std::max(R, p[i] + 1);
  auto bucket = [&](vtkIdType i) {
    const size_t k = lv ? std::min<size_t>(lv[i], K - 1) : 0;
    return k * static_cast<size_t>(R) + p[i];
  };
  offsets.assign(K * R + 1, 0);
  for (vtkIdType i = 0; i < n; i++)
    offsets[bucket(i) + 1]++;
  for (size_t r = 0; r < K * R; r++)
    offsets[r + 1] += offsets[r];
  std::vector<vtkIdType> cursor(offsets.begin(), offsets.end() - 1), order(n);
  for (vtkIdType i = 0; i < n; i++)
    order[cursor[bucket(i)]++] = i;
  return order;
}

/* nc components of n tuples of `a` as float32, in `order` when it is not
 * empty: a float array in its own order is used where it is (no copy:
 * 3.2 s for 18 M particles with copies through GetComponent). */
void Floats(vtkPBVRFloats& f, vtkDataArray* a, int nc, vtkIdType n,
  const std::vector<vtkIdType>& order)
{
  f.Source = a;
  f.Copy.clear();
  const bool isFloat = a->GetDataType() == VTK_FLOAT && a->GetNumberOfComponents() == nc;
  if (isFloat && order.empty())
  {
    f.Data = static_cast<const float*>(a->GetVoidPointer(0));
    return;
  }
  f.Copy.resize(static_cast<size_t>(nc) * n);
  if (isFloat)
  {
    const float* src = static_cast<const float*>(a->GetVoidPointer(0));
    for (vtkIdType i = 0; i < n; i++)
      std::copy_n(src + nc * order[i], nc, f.Copy.data() + nc * i);
  }
  else
    for (vtkIdType i = 0; i < n; i++)
      for (int c = 0; c < nc; c++)
        f.Copy[nc * i + c] = static_cast<float>(a->GetComponent(order.empty() ? i : order[i], c));
  f.Data = f.Copy.data();
}
}

vtkDataArray* vtkPBVRColorScalars(vtkPolyData* pd, const std::string& name)
{
  vtkDataArray* a = name.empty() ? pd->GetPointData()->GetScalars()
                                 : pd->GetPointData()->GetArray(name.c_str());
  return a && a->GetNumberOfComponents() == 1 ? a : nullptr;
}

bool vtkPBVRParticleBlock::Gather(vtkPolyData* pd, const std::string& scalarsName,
  bool mapScalars, bool& warnedNoColors, vtkObject* self)
{
  this->Data = pd;
  this->Count = pd->GetNumberOfPoints();
  const vtkIdType n = this->Count;
  const std::vector<double> sides = Fields::SidesOf(pd);
  const size_t K = std::max<size_t>(1, sides.size());
  std::vector<int64_t> offsets = BucketOffsets(pd, K);
  std::vector<vtkIdType> order;
  if (offsets.size() == 2)
    order = BucketOrder(pd, K, offsets);
  Floats(this->Points, pd->GetPoints()->GetData(), 3, n, order);

  vtkDataArray* scalars = mapScalars ? vtkPBVRColorScalars(pd, scalarsName) : nullptr;
  this->HasScalars = scalars != nullptr;
  this->ScalarsName = scalarsName;
  this->Rgb.clear();
  if (this->HasScalars)
    Floats(this->Scalars, scalars, 1, n, order);
  else /* the colour comes from the particles' bytes */
  {
    auto colors = vtkUnsignedCharArray::SafeDownCast(pd->GetPointData()->GetArray(Fields::Colors));
    if (colors && colors->GetNumberOfComponents() >= 3)
    {
      int nc = colors->GetNumberOfComponents();
      const unsigned char* c = colors->GetPointer(0);
      this->Rgb.resize(3 * static_cast<size_t>(n));
      for (vtkIdType i = 0; i < n; i++)
        std::copy_n(c + nc * (order.empty() ? i : order[i]), 3, this->Rgb.data() + 3 * i);
    }
    else if (!warnedNoColors)
    {
      warnedNoColors = true;
      vtkWarningWithObjectMacro(self,
        "Particles without a uint8 \"" << Fields::Colors
                                      << "\" array or a scalar array with a lookup table: drawn white.");
    }
  }

  vtkDataArray* normals = pd->GetPointData()->GetArray(Fields::Normals);
  this->HasNormals = normals && normals->GetNumberOfComponents() == 3;
  if (this->HasNormals)
    Floats(this->Normals, normals, 3, n, order);
  /* One level a side; K R + 1 offsets, or R + 1 for all the levels alike. */
  const size_t R = (offsets.size() - 1) % K == 0 ? (offsets.size() - 1) / K : offsets.size() - 1;
  const size_t levels = (offsets.size() - 1) % K == 0 ? K : 1;
  this->Levels.assign(levels, Level());
  for (size_t k = 0; k < levels; k++)
  {
    this->Levels[k].Side = sides.empty() ? 0.0 : sides[k];
    this->Levels[k].Offsets.assign(offsets.begin() + k * R, offsets.begin() + (k + 1) * R + 1);
  }
  this->GatherTime = pd->GetMTime();
  this->Uploaded = false;
  if (sides.empty() || *std::min_element(sides.begin(), sides.end()) <= 0.0)
  {
    vtkErrorWithObjectMacro(self, "Particles without " << Fields::ParticleSide
                                                       << " field data: not made by the "
                                                          "PBVR Layered Sampling filter?");
    return false;
  }
  return true;
}

bool vtkPBVRParticleBlock::UploadGL()
{
  if (this->Uploaded)
    return true;
  const size_t n = static_cast<size_t>(this->Count);
  const auto array = vtkOpenGLBufferObject::ArrayBuffer;
  if (!this->PointBuffer->Upload(this->Points.Data, 3 * n, array))
    return false;
  if (this->HasScalars)
  {
    if (!this->ScalarBuffer->Upload(this->Scalars.Data, n, array))
      return false;
  }
  else
  {
    std::vector<unsigned char> rgba(4 * n, 255);
    if (!this->Rgb.empty())
      for (size_t i = 0; i < n; i++)
        std::copy_n(this->Rgb.data() + 3 * i, 3, rgba.data() + 4 * i);
    if (!this->ColorBuffer->Upload(rgba, array))
      return false;
  }
  if (this->HasNormals && !this->NormalBuffer->Upload(this->Normals.Data, 3 * n, array))
    return false;
  this->Uploaded = true;
  return true;
}

void vtkPBVRParticleBlock::ReleaseGL()
{
  this->PointBuffer->ReleaseGraphicsResources();
  this->ColorBuffer->ReleaseGraphicsResources();
  this->NormalBuffer->ReleaseGraphicsResources();
  this->ScalarBuffer->ReleaseGraphicsResources();
  this->VAO->ReleaseGraphicsResources();
  this->Uploaded = false;
}

void vtkPBVRParticleInput::Release()
{
  for (auto& b : this->Blocks)
    b->ReleaseGL();
  this->Blocks.clear();
  this->Time = 0;
  this->Data = nullptr;
}

bool vtkPBVRParticleInput::Update(vtkDataObject* input, const std::string& scalarsName,
  bool mapScalars, vtkObject* self, bool* changed)
{
  const auto leaves = vtkPBVRIndexedLeaves<vtkPolyData>(input);
  bool same = input == this->Data && input && input->GetMTime() <= this->Time &&
    leaves.size() == this->Blocks.size();
  for (size_t i = 0; same && i < leaves.size(); i++)
  {
    const vtkPBVRParticleBlock& b = *this->Blocks[i];
    vtkPolyData* pd = leaves[i].first;
    same = b.Data == pd && pd->GetMTime() <= b.GatherTime && b.ScalarsName == scalarsName &&
      b.HasScalars == (mapScalars && vtkPBVRColorScalars(pd, scalarsName));
  }
  *changed = !same;
  if (same)
    return true;
  this->Release();
  for (const auto& leaf : leaves)
  {
    if (leaf.first->GetNumberOfPoints() == 0)
      continue;
    auto b = std::make_unique<vtkPBVRParticleBlock>();
    b->FlatIndex = leaf.second;
    if (!b->Gather(leaf.first, scalarsName, mapScalars, this->WarnedNoColors, self))
    {
      this->Release();
      return false;
    }
    this->Blocks.push_back(std::move(b));
  }
  this->Data = input;
  this->Time = input ? input->GetMTime() : 0;
  return true;
}

int vtkPBVRParticleInput::RepeatLevel() const
{
  int R = 0;
  for (const auto& b : this->Blocks)
    R = R == 0 ? b->RepeatLevel() : std::min(R, b->RepeatLevel());
  return R;
}

vtkIdType vtkPBVRParticleInput::Count() const
{
  vtkIdType n = 0;
  for (const auto& b : this->Blocks)
    n += b->Count;
  return n;
}

bool vtkPBVRParticleInput::Uploaded() const
{
  return std::all_of(
    this->Blocks.begin(), this->Blocks.end(), [](const auto& b) { return b->Uploaded; });
}

bool vtkPBVRParticleInput::UploadGL(vtkIdType* failed)
{
  for (auto& b : this->Blocks)
    if (!b->UploadGL())
    {
      *failed = b->Count;
      return false;
    }
  return true;
}

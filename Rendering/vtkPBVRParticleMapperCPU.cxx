// The CPU path of vtkPBVRParticleMapper: the frame and the blocks as
// pbvr_splat takes them, the passes splatted (or, under several ranks,
// composited by vtkPBVRPassCompositor) into the sums, which are uploaded
// for the blend (docs/cpu-rendering.md).
#include "vtkPBVRParticleMapperInternals.h"

#include <cmath>
#include <cstring>

namespace
{
/* The view, as the vertex shader takes it (GLSL's matrices are the
 * transposes of VTK's key matrices). */
pbvr_splat_view SplatView(const vtkPBVRParticleFrame& f)
{
  pbvr_splat_view view;
  std::memset(&view, 0, sizeof view);
  view.width = f.Width;
  view.height = f.Height;
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
    {
      view.mcdc[4 * i + j] = f.MCDC->GetElement(j, i);
      view.mcvc[4 * i + j] = f.MCVC->GetElement(j, i);
    }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      view.normal_matrix[3 * i + j] = f.Normals->GetElement(j, i);
  view.parallel = f.Parallel ? 1 : 0;
  return view;
}

/* The sampled lookup table into the view (its range in log10 for a log
 * table, as the shader takes it). */
void SetSplatTable(pbvr_splat_view& view, const vtkPBVRColorTable::Table& table)
{
  view.lut = table.Bytes.data();
  view.lut_size = static_cast<int>(table.Bytes.size() / 4);
  for (int k = 0; k < 2; k++)
    view.lut_range[k] = table.Log ? std::log10(table.Range[k]) : table.Range[k];
  view.lut_log = table.Log ? 1 : 0;
}

}

/* One splat block a level of each block, at the level's side. */
std::vector<pbvr_splat_block> vtkPBVRSplatBlocks(
  const vtkPBVRParticleInput& input, const vtkPBVRParticleFrame& f, bool useLut)
{
  std::vector<pbvr_splat_block> blocks;
  for (auto& b : input.Blocks)
    for (const vtkPBVRParticleBlock::Level& level : b->Levels)
    {
      pbvr_splat_block sb;
      std::memset(&sb, 0, sizeof sb);
      sb.xyz = b->Points.Data;
      sb.scalar = useLut && b->HasScalars ? b->Scalars.Data : nullptr;
      sb.rgb = !b->HasScalars && !b->Rgb.empty() ? b->Rgb.data() : nullptr;
      sb.rgb_components = 3;
      sb.normal = b->HasNormals ? b->Normals.Data : nullptr;
      sb.offsets = level.Offsets.data();
      sb.R = b->RepeatLevel();
      sb.side_at_unit_w = static_cast<float>(level.Side * f.PixelsAtUnitW);
      blocks.push_back(sb);
    }
  return blocks;
}

/* The frame as pbvr_splat takes it, with the scene's depth read back once
 * and the lookup table (*useLut: whether the particles' scalars go
 * through it). */
pbvr_splat_view vtkPBVRParticleMapper::SplatViewOf(
  vtkOpenGLRenderWindow* win, const Frame& f, bool* useLut)
{
  Internals& I = *this->Impl;
  const bool haveDepth = this->SceneDepthOnHost(win, f);
  pbvr_splat_view view = SplatView(f);
  view.seed = this->Seed;
  view.shading = this->Shading ? 1 : 0;
  view.ambient = static_cast<float>(this->Ambient);
  view.diffuse = static_cast<float>(this->Diffuse);
  view.max_side = static_cast<int>(I.MaxPointSize);
  view.scene_depth = haveDepth ? I.CPU.SceneDepth.data() : nullptr;
  *useLut = this->UpdateLookupTable();
  if (*useLut)
    SetSplatTable(view, I.Lut.Sampled);
  return view;
}

bool vtkPBVRParticleMapper::DrawPassesCPU(vtkOpenGLRenderWindow* win, const Frame& f, int passes)
{
  Internals& I = *this->Impl;
  const int w = f.Width, h = f.Height;
  const size_t pixels = static_cast<size_t>(w) * h;
  bool useLut = false;
  const pbvr_splat_view view = this->SplatViewOf(win, f, &useLut);
  const std::vector<pbvr_splat_block> blocks = vtkPBVRSplatBlocks(I.Input, f, useLut);
  const int nblocks = static_cast<int>(blocks.size());
  std::vector<float>& sum = I.Sums.HostSum;
  std::vector<float>& depthSum = I.Sums.HostDepthSum;
  sum.resize(4 * pixels);
  depthSum.resize(pixels);
  int64_t drawn = 0;
  vtkPBVRPassCompositor* ranks = I.Ranks.Frame;
  this->LastCompositeBytes = 0;
  this->MostHeldParticles = this->TotalHeldParticles = this->GetHeldParticleCount();
  if (ranks && this->CompositePasses)
  {
    const int rc = ranks->Composite(I.CPU.Splat.get(), view, blocks.data(), nblocks, passes,
      this->NumberOfThreads, this->GetHeldParticleCount(), sum.data(), depthSum.data(), &drawn);
    this->LastCompositeBytes = ranks->MostBytes;
    this->MostHeldParticles = ranks->MostHeld;
    this->TotalHeldParticles = ranks->TotalHeld;
    if (rc != 0)
    {
      vtkErrorMacro("Out of memory on a rank for compositing the passes (" << w << " x " << h << ").");
      return false;
    }
  }
  else
  {
    if (pbvr_splat(I.CPU.Splat.get(), &view, blocks.data(), nblocks, passes, this->NumberOfThreads,
          sum.data(), depthSum.data(), &drawn) != 0)
    {
      vtkErrorMacro("Out of memory for the CPU's pass images (" << w << " x " << h << ").");
      return false;
    }
    if (ranks)
      ranks->KeepShown(sum.data(), depthSum.data());
  }
  this->LastParticleCount = drawn;
  this->UploadSums(win, w, h);
  return true;
}

// The progressive passes of vtkPBVRParticleMapper: a still frame's passes
// kept as sums (the CPU's exact ones, composited under several ranks, or
// the GPU's), passes beyond the input's R added to them from the pass
// source while the view stays the same, and the noise left estimated from
// the passes themselves (docs/progressive.md).
#include "vtkPBVRParticleMapperInternals.h"

#include "vtkCommunicator.h"
#include "vtkDataObject.h"
#include "vtkMultiProcessController.h"
#include "vtkPBVRLeaves.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTimerLog.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

namespace
{
/* FNV-1a over bytes: a digest of the scene's depth and colour. */
double Digest(const void* data, size_t bytes)
{
  uint64_t h = UINT64_C(1469598103934665603);
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; i++)
    h = (h ^ p[i]) * UINT64_C(1099511628211);
  return static_cast<double>(h >> 11);
}
}

void vtkPBVRParticleMapper::SetPassSource(PassSource source)
{
  this->Impl->Refine.Source = std::move(source);
  this->Impl->Refine.Key.clear();
  this->Modified();
}

namespace
{
/* A data object's particle sets, by the address of their points' array:
 * what ParaView's delivery (a shallow copy) keeps. */
std::vector<const void*> LeavesOf(vtkDataObject* particles)
{
  std::vector<const void*> leaves;
  for (vtkPolyData* leaf : vtkPBVRLeaves<vtkPolyData>(particles))
    leaves.push_back(leaf->GetPoints() ? static_cast<const void*>(leaf->GetPoints()->GetData())
                                       : static_cast<const void*>(leaf));
  return leaves;
}
}

void vtkPBVRParticleMapper::SetRefinedParticles(vtkDataObject* particles)
{
  this->Impl->Refine.Continued = particles ? LeavesOf(particles) : std::vector<const void*>();
}

bool vtkPBVRParticleMapper::GetRefining() const
{
  return this->Impl->Refine.Refining;
}

int vtkPBVRParticleMapper::GetRefinementCount() const
{
  return this->Impl->Refine.Count;
}

const std::vector<double>& vtkPBVRParticleMapper::GetRefinementHistory() const
{
  return this->Impl->Refine.History;
}

/* Progressive passes go on from this frame: a still frame of all the
 * input's passes, with a source and room for more passes, on either path
 * (under several ranks where every rank agrees; a rank without particles
 * draws none of the passes). */
bool vtkPBVRParticleMapper::RefinesFrame(vtkDataObject* input, int path, int passes)
{
  const Internals& I = *this->Impl;
  const bool continued = I.Refine.Continued.empty() || LeavesOf(input) == I.Refine.Continued;
  const char* env = std::getenv("PBVR_PROGRESSIVE");
  const std::string off = env ? env : "";
  if (off == "off" || off == "0")
    return false;
  const bool allPasses =
    passes == I.Input.RepeatLevel() || (I.Ranks.Frame && I.Input.Blocks.empty());
  const bool mine = continued && !I.Interactive && I.Refine.Source && this->MaximumPasses > passes &&
    this->RepeatLevel == 0 && allPasses && (path == CPU || path == OPENGL);
  if (!I.Ranks.Frame)
    return mine;
  int yes = mine ? 1 : 0, all = 0;
  I.Ranks.Frame->GetController()->AllReduce(&yes, &all, 1, vtkCommunicator::MIN_OP);
  return all == 1;
}

/* A value agreed by every rank (op: vtkCommunicator's MAX_OP, MIN_OP,
 * SUM_OP); the value itself for one process. */
double vtkPBVRParticleMapper::AllRanks(double value, int op) const
{
  vtkPBVRPassCompositor* ranks = this->Impl->Ranks.Frame;
  double all = value;
  if (ranks)
    ranks->GetController()->AllReduce(&value, &all, 1, op);
  return all;
}

/* The scene's grey ((r + g + b) / 3) behind the particles, read once per
 * frame: what a pass shows where it kept no particle. */
void vtkPBVRParticleMapper::ReadSceneGrey(vtkOpenGLRenderWindow* win, const Frame& f)
{
  Internals::Refinement& P = this->Impl->Refine;
  vtkOpenGLState* ostate = win->GetState();
  unsigned int frameFBO = 0, frameDrawBuffer = 0;
  ostate->GetCurrentDrawFramebufferState(frameFBO, frameDrawBuffer);
  const size_t pixels = static_cast<size_t>(f.Width) * f.Height;
  std::vector<float> rgba(4 * pixels, 0.0f);
  ostate->PushFramebufferBindings();
  ostate->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, frameFBO);
  ostate->vtkglPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(f.X0, f.Y0, f.Width, f.Height, GL_RGBA, GL_FLOAT, rgba.data());
  ostate->PopFramebufferBindings();
  P.SceneGrey.resize(pixels);
  for (size_t q = 0; q < pixels; q++)
    P.SceneGrey[q] = (rgba[4 * q] + rgba[4 * q + 1] + rgba[4 * q + 2]) / 3.0f;
}

/* What the frame's sums depend on: the view, the settings that shade, the
 * input, the lookup table, the scene behind (not the limits, which only say
 * when to stop). A still frame with the key of the sums adds passes to
 * them. */
std::vector<double> vtkPBVRParticleMapper::RefinementKey(
  const Frame& f, vtkDataObject* input, int path)
{
  Internals& I = *this->Impl;
  std::vector<double> key;
  for (vtkMatrix4x4* m : { f.MCDC.GetPointer(), f.MCVC.GetPointer() })
    key.insert(key.end(), m->GetData(), m->GetData() + 16);
  key.insert(key.end(),
    { double(path), double(f.Width), double(f.Height), double(f.X0), double(f.Y0), double(this->Seed),
      double(this->Shading), this->Ambient, this->Diffuse, double(this->NumberOfThreads),
      double(this->RefineByRegion),
      double(input ? input->GetMTime() : 0),
      double(this->LookupTable ? this->LookupTable->GetMTime() : 0),
      Digest(I.CPU.SceneDepth.data(), I.CPU.SceneDepth.size() * sizeof(float)),
      Digest(I.Refine.SceneGrey.data(), I.Refine.SceneGrey.size() * sizeof(float)) });
  return key;
}

/* The noise left after P.Passes passes, and whether the frame is done;
 * under several ranks, over the pixels each shows, the same on every rank. */
void vtkPBVRParticleMapper::UpdateNoise(vtkOpenGLRenderWindow* win, const Frame& f)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  const size_t pixels = static_cast<size_t>(f.Width) * f.Height;
  if (P.Path == OPENGL)
    this->ReadExactSumsGL(win, f, P.Exact.data());
  size_t covered = 0;
  const int32_t* passesAt = P.PixelPasses.empty() ? nullptr : P.PixelPasses.data();
  /* Under several ranks, the pixels this one shows. */
  std::vector<unsigned char> shown(I.Ranks.Frame ? pixels : 0);
  for (size_t q = 0; q < shown.size(); q++)
    shown[q] = I.Ranks.Frame->Shows(q) ? 1 : 0;
  if (!I.Ranks.Frame || P.Passes < 2)
    P.Noise = pbvr_splat_noise(P.Exact.data(), P.SceneGrey.data(), passesAt, pixels, P.Passes,
      this->NoisePercentile, &covered);
  else
  {
    std::vector<double> errors(pixels);
    errors.resize(pbvr_splat_pixel_errors(P.Exact.data(), P.SceneGrey.data(), passesAt,
      shown.data(), pixels, P.Passes, errors.data()));
    P.Noise = I.Ranks.Frame->SharedPercentile(errors, this->NoisePercentile, &covered);
  }
  const bool converged =
    P.Passes >= MinimumRefinedPasses && P.Noise >= 0.0 && P.Noise <= this->NoiseTarget;
  P.Refining = !converged && !P.Failed && P.Passes < this->MaximumPasses && P.Source;
  if (P.ByRegion && P.Refining && P.Passes >= MinimumRefinedPasses)
    this->NarrowRegion(f, shown.empty() ? nullptr : shown.data());
}

/* Region by region: the tiles open where a noisy pixel is around them (the
 * noisy ones of every rank's shown pixels joined; a tile closed opens again
 * when its pixels are above a lower target), and the region the source
 * samples for; shown: the pixels this rank shows (nullptr: all). */
void vtkPBVRParticleMapper::NarrowRegion(const Frame& f, const unsigned char* shown)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  const int w = f.Width, h = f.Height, tile = RegionTile(w, h);
  const size_t pixels = static_cast<size_t>(w) * h;
  const size_t tiles = static_cast<size_t>((w + tile - 1) / tile) * ((h + tile - 1) / tile);
  if (P.OpenTiles.empty())
  {
    P.OpenTiles.assign(tiles, 1);
    P.Open.assign(pixels, 1);
    P.PixelPasses.assign(pixels, P.Passes);
  }
  std::vector<unsigned char> noisy(tiles, 0);
  pbvr_splat_noisy_tiles(P.Exact.data(), P.SceneGrey.data(), P.PixelPasses.data(), shown, w, h,
    tile, P.Passes, this->NoiseTarget, noisy.data());
  if (I.Ranks.Frame)
  {
    std::vector<unsigned char> all(tiles);
    I.Ranks.Frame->GetController()->AllReduce(
      noisy.data(), all.data(), static_cast<vtkIdType>(tiles), vtkCommunicator::MAX_OP);
    noisy.swap(all);
  }
  pbvr_splat_open_tiles(noisy.data(), w, h, tile, P.OpenTiles.data(), P.Open.data());
  P.View.open = P.Open.data();
  P.Region.width = w;
  P.Region.height = h;
  P.Region.tile = tile;
  P.Region.open_tiles = P.OpenTiles.data();
  P.Region.side_at_unit_w = P.SideAtUnitW;
  std::copy(P.View.mcdc, P.View.mcdc + 16, P.Region.mcdc);
}

/* After a chunk of n passes drawn by region: the open pixels' passes, and
 * a pass's particles now (the chunks' sizes follow them). */
void vtkPBVRParticleMapper::CountRegionPasses(int n, int64_t drawn)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  if (P.PixelPasses.empty())
    return;
  for (size_t q = 0; q < P.PixelPasses.size(); q++)
    P.PixelPasses[q] += P.Open[q] ? n : 0;
  P.PerPass = std::max(1.0, this->FrameParticles(drawn) / n);
}

/* The frame's particles of which this rank holds `mine`: every rank's
 * together where each draws its own (composited), else its own (alone, or
 * every particle gathered on each rank). */
double vtkPBVRParticleMapper::FrameParticles(int64_t mine) const
{
  const bool own = this->Impl->Ranks.Frame && this->CompositePasses;
  return own ? this->AllRanks(double(mine), vtkCommunicator::SUM_OP) : double(mine);
}

/* The float sums of pixels that stopped sooner scaled to the frame's
 * passes, so that the resolve (one R for all) shows their own passes'
 * mean: Σ colour, hits and Σ depth alike times R / R_q. */
void vtkPBVRParticleMapper::ScaleStoppedPixels(size_t pixels)
{
  Internals& I = *this->Impl;
  const Internals::Refinement& P = I.Refine;
  if (P.PixelPasses.size() != pixels)
    return;
  for (size_t q = 0; q < pixels; q++)
  {
    const int32_t r = P.PixelPasses[q];
    if (r <= 0 || r >= P.Passes)
      continue;
    const float scale = static_cast<float>(double(P.Passes) / r);
    for (int k = 0; k < 4; k++)
      I.Sums.HostSum[4 * q + k] *= scale;
    I.Sums.HostDepthSum[q] *= scale;
  }
}

/* The passes of the next chunk: about PassChunkParticles (at least
 * ChunkPassesAtLeast within PassChunkParticlesAtMost), at most up to
 * MaximumPasses; in steps (RefinementSeconds > 0), at most StepChunk; up
 * to MinimumRefinedPasses first, then at most what the noise asks for: it
 * falls as 1 / sqrt(passes), so the target is reached at about passes
 * (noise / target)² (at least an eighth of the passes so far, so that a
 * chunk's fixed costs stay a small part). */
int vtkPBVRParticleMapper::ChunkPasses() const
{
  const Internals::Refinement& P = this->Impl->Refine;
  const int atLeast = std::min(ChunkPassesAtLeast, int(PassChunkParticlesAtMost / P.PerPass));
  int n = std::max({ 1, atLeast, int(PassChunkParticles / P.PerPass) });
  if (this->RefinementSeconds > 0.0)
    n = std::min(n, P.StepChunk);
  if (P.Passes < MinimumRefinedPasses) /* too few passes to tell the noise by */
    n = std::min(n, MinimumRefinedPasses - P.Passes);
  else if (P.Noise > 0.0 && this->NoiseTarget > 0.0)
  {
    const double ratio = P.Noise / this->NoiseTarget;
    const double wanted = std::max(double(MinimumRefinedPasses), P.Passes * ratio * ratio);
    const double more = std::max(std::ceil(wanted) - P.Passes, std::ceil(P.Passes / 8.0));
    n = std::min(n, int(std::min(more, 65536.0)));
  }
  return std::max(1, std::min(this->MaximumPasses - P.Passes, n));
}

/* In steps, the next chunk's passes from the last one's time: doubled while
 * a chunk takes under half a step, halved past a step, so that a frame
 * stays within about its step whatever a chunk's fixed costs. */
void vtkPBVRParticleMapper::PaceChunks(int passes, double seconds)
{
  Internals::Refinement& P = this->Impl->Refine;
  if (seconds < 0.5 * this->RefinementSeconds)
    P.StepChunk = std::min(65536, 2 * passes);
  else if (seconds > this->RefinementSeconds)
    P.StepChunk = std::max(1, passes / 2);
  else
    P.StepChunk = passes;
}

/* Passes 0 .. n - 1 of in added to the frame's sums by its path: the
 * particles drawn, or -1 when memory (or, on the GPU, an upload) failed
 * (on some rank: every rank knows). */
int64_t vtkPBVRParticleMapper::AddPasses(
  vtkOpenGLRenderWindow* win, const Frame& f, vtkPBVRParticleInput& in, int n)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  if (P.Path == OPENGL)
  {
    vtkIdType failed = 0;
    return in.UploadGL(&failed) ? this->AddPassesGL(win, f, in, n) : -1;
  }
  const std::vector<pbvr_splat_block> blocks = vtkPBVRSplatBlocks(in, f, P.UseLut);
  const int nblocks = static_cast<int>(blocks.size());
  for (const pbvr_splat_block& b : blocks)
    P.SideAtUnitW = std::max(P.SideAtUnitW, b.side_at_unit_w);
  int64_t drawn = 0;
  vtkPBVRPassCompositor* ranks = I.Ranks.Frame;
  if (ranks && this->CompositePasses)
  {
    const int rc = ranks->CompositeMore(I.CPU.Splat.get(), P.View, blocks.data(), nblocks, n,
      this->NumberOfThreads, this->GetHeldParticleCount(), P.Exact.data(), &drawn);
    this->LastCompositeBytes = std::max<vtkIdType>(this->LastCompositeBytes, ranks->MostBytes);
    this->MostHeldParticles = ranks->MostHeld;
    this->TotalHeldParticles = ranks->TotalHeld;
    return rc == 0 ? drawn : -1;
  }
  return pbvr_splat_accumulate(I.CPU.Splat.get(), &P.View, blocks.data(), nblocks, 0, n,
           this->NumberOfThreads, P.Exact.data(), &drawn) == 0
    ? drawn
    : -1;
}

/* Passes P.Passes .. P.Passes + n - 1 from the source, added to the sums;
 * the particles drawn, or -1 when the source or memory failed (on some
 * rank: every rank knows). */
int64_t vtkPBVRParticleMapper::AddSourcePasses(vtkOpenGLRenderWindow* win, const Frame& f, int n)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  vtkSmartPointer<vtkDataObject> extra =
    P.Source(P.Passes, n, P.OpenTiles.empty() ? nullptr : &P.Region);
  vtkPBVRParticleInput chunk;
  bool changed = false;
  const std::string scalarsName = this->ColorArrayName ? this->ColorArrayName : "";
  /* A rank without particles has no source's passes, and draws none. */
  const bool ok = extra
    ? chunk.Update(extra, scalarsName, this->LookupTable != nullptr, this, &changed) &&
      (chunk.Blocks.empty() || chunk.RepeatLevel() >= n)
    : I.Ranks.Frame && I.Input.Blocks.empty();
  if (this->AllRanks(ok ? 1.0 : 0.0, vtkCommunicator::MIN_OP) < 1.0)
    return -1;
  const int64_t drawn = this->AddPasses(win, f, chunk, n);
  chunk.Release(); /* its GPU buffers, where the OpenGL path drew it */
  return drawn;
}

/* New sums for a still frame: zero, on the GPU too, and the ranks'
 * composited ones dropped. */
void vtkPBVRParticleMapper::StartRefinement(vtkOpenGLRenderWindow* win, size_t pixels)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  P.Exact.assign(PBVR_SPLAT_EXACT * pixels, 0);
  P.ByRegion = this->RefineByRegion && P.Path == CPU;
  P.OpenTiles.clear();
  P.Open.clear();
  P.PixelPasses.clear();
  P.SideAtUnitW = 0.0f;
  P.Failed = false;
  P.History.clear();
  P.Count++;
  if (P.Path == OPENGL)
    this->ClearSumsGL(win);
  if (I.Ranks.Frame && this->CompositePasses)
    I.Ranks.Frame->RestartSums();
}

/* The sums where the resolve reads them: the CPU's as floats, uploaded
 * (each rank's gathered particles: the pixels it shows); the GPU's are
 * (under several ranks, kept only where this rank shows the pixel, the
 * whole sums kept on the host for the next step). */
void vtkPBVRParticleMapper::FinishRefinedFrame(vtkOpenGLRenderWindow* win, const Frame& f)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  if (P.Path == OPENGL)
  {
    if (I.Ranks.Frame) /* the pixels it shows (shared at the frame's start), the whole sums kept */
      this->KeepShownPixelsGL(win, f, &P.WholeSum, &P.WholeDepthSum);
    return;
  }
  const size_t pixels = static_cast<size_t>(f.Width) * f.Height;
  I.Sums.HostSum.resize(4 * pixels);
  I.Sums.HostDepthSum.resize(pixels);
  pbvr_splat_exact_to_float(
    I.Refine.Exact.data(), pixels, I.Sums.HostSum.data(), I.Sums.HostDepthSum.data());
  this->ScaleStoppedPixels(pixels);
  if (I.Ranks.Frame && !this->CompositePasses)
    I.Ranks.Frame->KeepShown(I.Sums.HostSum.data(), I.Sums.HostDepthSum.data());
  this->UploadSums(win, f.Width, f.Height);
}

/* New sums of the input's kept passes (their key, the particles a pass),
 * and the noise left in them: the particles drawn, or -1 when memory for
 * the pass images ran out. */
int64_t vtkPBVRParticleMapper::DrawKeptPasses(
  vtkOpenGLRenderWindow* win, const Frame& f, const std::vector<double>& key, int kept)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  P.Key = key;
  this->StartRefinement(win, static_cast<size_t>(f.Width) * f.Height);
  const int64_t drawn = this->AddPasses(win, f, I.Input, kept);
  if (drawn < 0)
  {
    vtkErrorMacro("Out of memory for the pass images (" << f.Width << " x " << f.Height << ").");
    P.Key.clear();
    return -1;
  }
  P.Passes = kept;
  P.PerPass = std::max(1.0, this->FrameParticles(I.Input.Count()) / std::max(1, kept));
  this->UpdateNoise(win, f);
  return drawn;
}

/* A still frame with progressive passes: the input's R passes into new
 * sums (or the sums kept, when the frame's key is theirs on every rank),
 * then further passes from the source, chunk by chunk, until the noise
 * target or MaximumPasses is reached, or RefinementSeconds have passed
 * (0: until done); *passes becomes the passes in the sums. */
bool vtkPBVRParticleMapper::DrawRefined(
  vtkOpenGLRenderWindow* win, const Frame& f, vtkDataObject* input, int path, int* passes)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  vtkNew<vtkTimerLog> clock;
  clock->StartTimer();
  const size_t pixels = static_cast<size_t>(f.Width) * f.Height;
  P.Path = path;
  this->LastCompositeBytes = 0;
  if (path == CPU)
    P.View = this->SplatViewOf(win, f, &P.UseLut);
  else
  {
    this->SizePassImages(win, f.Width, f.Height);
    this->SceneDepthOnHost(win, f); /* for the key, and the pixels each rank shows */
  }
  this->ReadSceneGrey(win, f);
  const std::vector<double> key = this->RefinementKey(f, input, path);
  const int kept = *passes;
  const bool masked = path == OPENGL && I.Ranks.Frame; /* the GPU's sums, shown pixels only */
  const bool mine = key == P.Key && P.Passes >= kept &&
    P.Exact.size() == PBVR_SPLAT_EXACT * pixels && (!masked || P.WholeSum.size() == 4 * pixels);
  const bool resume = this->AllRanks(mine ? 1.0 : 0.0, vtkCommunicator::MIN_OP) == 1.0;
  if (resume && masked)
  {
    I.Sums.HostSum = P.WholeSum;
    I.Sums.HostDepthSum = P.WholeDepthSum;
    this->UploadSums(win, f.Width, f.Height);
  }
  if (resume && !P.Open.empty())
    P.View.open = P.Open.data(); /* the parts still open, as the sums were left */
  if (resume)
    this->UpdateNoise(win, f); /* under the limits as they are now */
  int64_t drawn = resume ? 0 : this->DrawKeptPasses(win, f, key, kept);
  if (drawn < 0)
    return false;
  const bool stepping = this->RefinementSeconds > 0.0;
  /* In steps, a refinement's first frame is the kept passes alone, shown at
   * once (after a drag, no step's wait); the next frames add the passes. */
  for (bool frameEnds = stepping && !resume; P.Refining && !frameEnds;)
  {
    const int n = this->ChunkPasses();
    vtkNew<vtkTimerLog> chunkClock;
    chunkClock->StartTimer();
    const int64_t more = this->AddSourcePasses(win, f, n);
    chunkClock->StopTimer();
    this->PaceChunks(n, this->AllRanks(chunkClock->GetElapsedTime(), vtkCommunicator::MAX_OP));
    P.Failed = more < 0; /* the frame stays as far as it got */
    drawn += std::max<int64_t>(0, more);
    P.Passes += P.Failed ? 0 : n;
    if (!P.Failed)
      this->CountRegionPasses(n, more);
    clock->StopTimer();
    frameEnds = stepping &&
      this->AllRanks(clock->GetElapsedTime(), vtkCommunicator::MAX_OP) >= this->RefinementSeconds;
    /* The noise (a pass over the frame's pixels) after every chunk when the
     * frame is finished here, at the end of a step otherwise. */
    if (!stepping || frameEnds || P.Failed || P.Passes >= this->MaximumPasses)
      this->UpdateNoise(win, f);
  }
  this->FinishRefinedFrame(win, f);
  this->LastParticleCount = drawn;
  this->LastNoise = P.Noise;
  P.History.insert(P.History.end(), { double(P.Passes), P.Noise });
  *passes = P.Passes;
  return true;
}

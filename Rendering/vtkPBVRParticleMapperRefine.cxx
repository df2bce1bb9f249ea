// The progressive passes of vtkPBVRParticleMapper (the CPU path): a still
// frame's passes kept as exact sums, passes beyond the input's R added to
// them from the pass source while the view stays the same, and the noise
// left estimated from the passes themselves (docs/progressive.md).
#include "vtkPBVRParticleMapperInternals.h"

#include "vtkDataObject.h"
#include "vtkTimerLog.h"

#include <algorithm>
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
 * input's passes on the CPU, by this process alone, with a source and room
 * for more passes. */
bool vtkPBVRParticleMapper::RefinesFrame(int path, int passes) const
{
  const Internals& I = *this->Impl;
  const char* env = std::getenv("PBVR_PROGRESSIVE");
  const std::string off = env ? env : "";
  if (off == "off" || off == "0")
    return false;
  return !I.Interactive && path == CPU && !I.Ranks.Frame && I.Refine.Source &&
    this->MaximumPasses > passes && passes == I.Input.RepeatLevel() && this->RepeatLevel == 0;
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
std::vector<double> vtkPBVRParticleMapper::RefinementKey(const Frame& f, vtkDataObject* input)
{
  Internals& I = *this->Impl;
  std::vector<double> key;
  for (vtkMatrix4x4* m : { f.MCDC.GetPointer(), f.MCVC.GetPointer() })
    key.insert(key.end(), m->GetData(), m->GetData() + 16);
  key.insert(key.end(),
    { double(f.Width), double(f.Height), double(f.X0), double(f.Y0), double(this->Seed),
      double(this->Shading), this->Ambient, this->Diffuse, double(this->NumberOfThreads),
      double(input ? input->GetMTime() : 0),
      double(this->LookupTable ? this->LookupTable->GetMTime() : 0),
      Digest(I.CPU.SceneDepth.data(), I.CPU.SceneDepth.size() * sizeof(float)),
      Digest(I.Refine.SceneGrey.data(), I.Refine.SceneGrey.size() * sizeof(float)) });
  return key;
}

/* The noise left after P.Passes passes, and whether the frame is done. */
void vtkPBVRParticleMapper::UpdateNoise(size_t pixels)
{
  Internals::Refinement& P = this->Impl->Refine;
  size_t covered = 0;
  P.Noise = pbvr_splat_noise(
    P.Exact.data(), P.SceneGrey.data(), pixels, P.Passes, this->NoisePercentile, &covered);
  const bool converged =
    P.Passes >= MinimumRefinedPasses && P.Noise >= 0.0 && P.Noise <= this->NoiseTarget;
  P.Refining = !converged && !P.Failed && P.Passes < this->MaximumPasses && P.Source;
}

/* The passes of the next chunk: about PassChunkParticles, at most up to
 * MaximumPasses; in steps (RefinementSeconds > 0), at most StepChunk. */
int vtkPBVRParticleMapper::ChunkPasses() const
{
  const Internals::Refinement& P = this->Impl->Refine;
  int n = std::max(1, int(PassChunkParticles / P.PerPass));
  if (this->RefinementSeconds > 0.0)
    n = std::min(n, P.StepChunk);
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

/* Passes P.Passes .. P.Passes + n - 1 from the source, added to the sums;
 * the particles drawn, or -1 when the source or memory failed. */
int64_t vtkPBVRParticleMapper::AddSourcePasses(
  const Frame& f, const pbvr_splat_view& view, bool useLut, int n)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  vtkSmartPointer<vtkDataObject> extra = P.Source(P.Passes, n);
  vtkPBVRParticleInput chunk;
  bool changed = false;
  const std::string scalarsName = this->ColorArrayName ? this->ColorArrayName : "";
  if (!extra || !chunk.Update(extra, scalarsName, this->LookupTable != nullptr, this, &changed) ||
    chunk.RepeatLevel() < n)
    return -1;
  const std::vector<pbvr_splat_block> blocks = vtkPBVRSplatBlocks(chunk, f, useLut);
  int64_t drawn = 0;
  if (pbvr_splat_accumulate(I.CPU.Splat.get(), &view, blocks.data(), int(blocks.size()), 0, n,
        this->NumberOfThreads, P.Exact.data(), &drawn) != 0)
    return -1;
  return drawn;
}

/* A still frame on the CPU with progressive passes: the input's R passes
 * into new exact sums (or the sums kept, when the frame's key is theirs),
 * then further passes from the source, chunk by chunk, until the noise
 * target or MaximumPasses is reached, or RefinementSeconds have passed
 * (0: until done); *passes becomes the passes in the sums. */
bool vtkPBVRParticleMapper::DrawRefinedCPU(
  vtkOpenGLRenderWindow* win, const Frame& f, vtkDataObject* input, int* passes)
{
  Internals& I = *this->Impl;
  Internals::Refinement& P = I.Refine;
  vtkNew<vtkTimerLog> clock;
  clock->StartTimer();
  const size_t pixels = static_cast<size_t>(f.Width) * f.Height;
  bool useLut = false;
  pbvr_splat_view view = this->SplatViewOf(win, f, &useLut);
  this->ReadSceneGrey(win, f);
  const std::vector<double> key = this->RefinementKey(f, input);
  const int kept = *passes;
  const bool resume =
    key == P.Key && P.Passes >= kept && P.Exact.size() == PBVR_SPLAT_EXACT * pixels;
  if (resume)
    this->UpdateNoise(pixels); /* under the limits as they are now */
  int64_t drawn = 0;
  if (!resume)
  {
    P.Key = key;
    P.Exact.assign(PBVR_SPLAT_EXACT * pixels, 0);
    P.Failed = false;
    P.History.clear();
    P.Count++;
    const std::vector<pbvr_splat_block> blocks = vtkPBVRSplatBlocks(I.Input, f, useLut);
    if (pbvr_splat_accumulate(I.CPU.Splat.get(), &view, blocks.data(), int(blocks.size()), 0, kept,
          this->NumberOfThreads, P.Exact.data(), &drawn) != 0)
    {
      vtkErrorMacro("Out of memory for the CPU's pass images (" << f.Width << " x " << f.Height << ").");
      P.Key.clear();
      return false;
    }
    P.Passes = kept;
    P.PerPass = std::max<double>(1.0, double(I.Input.Count()) / std::max(1, kept));
    this->UpdateNoise(pixels);
  }
  const bool stepping = this->RefinementSeconds > 0.0;
  for (bool frameEnds = false; P.Refining && !frameEnds;)
  {
    const int n = this->ChunkPasses();
    vtkNew<vtkTimerLog> chunkClock;
    chunkClock->StartTimer();
    const int64_t more = this->AddSourcePasses(f, view, useLut, n);
    chunkClock->StopTimer();
    this->PaceChunks(n, chunkClock->GetElapsedTime());
    P.Failed = more < 0; /* the frame stays as far as it got */
    drawn += std::max<int64_t>(0, more);
    P.Passes += P.Failed ? 0 : n;
    clock->StopTimer();
    frameEnds = stepping && clock->GetElapsedTime() >= this->RefinementSeconds;
    /* The noise (a pass over the frame's pixels) after every chunk when the
     * frame is finished here, at the end of a step otherwise. */
    if (!stepping || frameEnds || P.Failed || P.Passes >= this->MaximumPasses)
      this->UpdateNoise(pixels);
  }
  I.Sums.HostSum.resize(4 * pixels);
  I.Sums.HostDepthSum.resize(pixels);
  pbvr_splat_exact_to_float(P.Exact.data(), pixels, I.Sums.HostSum.data(), I.Sums.HostDepthSum.data());
  this->LastParticleCount = drawn;
  this->LastNoise = P.Noise;
  P.History.insert(P.History.end(), { double(P.Passes), P.Noise });
  this->UploadSums(win, f.Width, f.Height);
  *passes = P.Passes;
  return true;
}

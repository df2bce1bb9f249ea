// The frame of vtkPBVRParticleMapper around the passes, both paths: the
// scene's depth read once (into host memory or a texture), the sums on the
// GPU (uploaded from the CPU's, or kept only where this rank shows the
// pixel), and their mean blended into the frame with its depth and alpha.
#include "vtkPBVRParticleMapperInternals.h"
#include "vtkPBVRParticleShaders.h"

#include "vtkOpenGLError.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkShaderProgram.h"

#include <algorithm>
#include <cmath>

/* The scene's depth in the frame being drawn, read once: into host memory
 * (I.CPU.SceneDepth) or into the texture I.GL.SceneDepth. False, with a
 * warning, when it could not be read. */
bool vtkPBVRParticleMapper::ReadSceneDepth(vtkOpenGLRenderWindow* win, const Frame& f, bool toHost)
{
  Internals& I = *this->Impl;
  vtkOpenGLState* ostate = win->GetState();
  unsigned int frameFBO = 0, frameDrawBuffer = 0;
  ostate->GetCurrentDrawFramebufferState(frameFBO, frameDrawBuffer);
  if (toHost)
    I.CPU.SceneDepth.resize(static_cast<size_t>(f.Width) * f.Height);
  ostate->PushFramebufferBindings();
  while (glGetError() != GL_NO_ERROR)
  {
  }
  ostate->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, frameFBO);
  if (toHost)
  {
    ostate->vtkglPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(
      f.X0, f.Y0, f.Width, f.Height, GL_DEPTH_COMPONENT, GL_FLOAT, I.CPU.SceneDepth.data());
  }
  else
  {
    vtkPBVRGL::Size(I.GL.SceneDepth, win, f.Width, f.Height, true);
    I.GL.SceneDepth->Activate();
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, f.X0, f.Y0, f.Width, f.Height);
    I.GL.SceneDepth->Deactivate();
  }
  const bool haveDepth = glGetError() == GL_NO_ERROR;
  ostate->PopFramebufferBindings();
  if (!haveDepth)
    vtkWarningMacro("Could not read the scene's depth: particles are not occluded by it.");
  return haveDepth;
}

/* The scene's depth on the host (1 where it could not be read); under
 * several ranks, the nearest scene of all and the pixels this one shows.
 * False when the depth could not be read, or the ranks not share it. */
bool vtkPBVRParticleMapper::SceneDepthOnHost(vtkOpenGLRenderWindow* win, const Frame& f)
{
  Internals& I = *this->Impl;
  const bool haveDepth = this->ReadSceneDepth(win, f, true);
  if (!haveDepth)
    std::fill(I.CPU.SceneDepth.begin(), I.CPU.SceneDepth.end(), 1.0f);
  if (I.Ranks.Frame && !I.Ranks.Frame->ShareScene(I.CPU.SceneDepth.data(), I.CPU.SceneDepth.size()))
    return false;
  return haveDepth;
}

/* The sums into the textures the resolve reads. */
void vtkPBVRParticleMapper::UploadSums(vtkOpenGLRenderWindow* win, int w, int h)
{
  Internals& I = *this->Impl;
  vtkPBVRGL::Size(I.Sums.Sum, win, w, h, false);
  vtkPBVRGL::Size(I.Sums.DepthSum, win, w, h, false);
  win->GetState()->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  I.Sums.Sum->Activate();
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, I.Sums.HostSum.data());
  I.Sums.Sum->Deactivate();
  I.Sums.DepthSum->Activate();
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_FLOAT, I.Sums.HostDepthSum.data());
  I.Sums.DepthSum->Deactivate();
}

void vtkPBVRParticleMapper::KeepShownPixelsGL(vtkOpenGLRenderWindow* win, const Frame& f,
  std::vector<float>* wholeSum, std::vector<float>* wholeDepthSum)
{
  /* The GPU's sums, read back, zeroed where another rank shows the pixel
   * (SceneDepthOnHost said which, earlier in the frame), and uploaded again
   * (a few milliseconds a frame, under MPI only); the whole sums as read
   * into wholeSum and wholeDepthSum when given. */
  Internals& I = *this->Impl;
  const size_t pixels = static_cast<size_t>(f.Width) * f.Height;
  I.Sums.HostSum.resize(4 * pixels);
  I.Sums.HostDepthSum.resize(pixels);
  win->GetState()->vtkglPixelStorei(GL_PACK_ALIGNMENT, 4);
  I.Sums.Sum->Activate();
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, I.Sums.HostSum.data());
  I.Sums.Sum->Deactivate();
  I.Sums.DepthSum->Activate();
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RED, GL_FLOAT, I.Sums.HostDepthSum.data());
  I.Sums.DepthSum->Deactivate();
  if (wholeSum && wholeDepthSum)
  {
    *wholeSum = I.Sums.HostSum;
    *wholeDepthSum = I.Sums.HostDepthSum;
  }
  I.Ranks.Frame->KeepShown(I.Sums.HostSum.data(), I.Sums.HostDepthSum.data());
  this->UploadSums(win, f.Width, f.Height);
}

/* The GPU's sums read back as exact sums (pbvr_splat_accumulate's units,
 * rounded from the floats), for the noise left: colour and hits from the
 * sum, Σ depth and Σ (r + g + b)² from the depth sum's red and green. */
void vtkPBVRParticleMapper::ReadExactSumsGL(
  vtkOpenGLRenderWindow* win, const Frame& f, uint64_t* exact)
{
  Internals& I = *this->Impl;
  const size_t pixels = static_cast<size_t>(f.Width) * f.Height;
  std::vector<float> sum(4 * pixels), depth(4 * pixels);
  win->GetState()->vtkglPixelStorei(GL_PACK_ALIGNMENT, 4);
  I.Sums.Sum->Activate();
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, sum.data());
  I.Sums.Sum->Deactivate();
  I.Sums.DepthSum->Activate();
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, depth.data());
  I.Sums.DepthSum->Deactivate();
  const double level = 65535.0, depthUnit = 4294967296.0;
  for (size_t q = 0; q < pixels; q++)
  {
    uint64_t* e = exact + PBVR_SPLAT_EXACT * q;
    for (int j = 0; j < 3; j++)
      e[j] = static_cast<uint64_t>(std::llround(std::max(0.0f, sum[4 * q + j]) * level));
    e[3] = static_cast<uint64_t>(std::llround(std::max(0.0f, sum[4 * q + 3])));
    e[4] = static_cast<uint64_t>(std::llround(std::max(0.0f, depth[4 * q]) * depthUnit));
    e[5] = static_cast<uint64_t>(std::llround(std::max(0.0f, depth[4 * q + 1]) * level * level));
  }
}

void vtkPBVRParticleMapper::Resolve(vtkOpenGLRenderWindow* win, const Frame& f, int passes)
{
  Internals& I = *this->Impl;
  vtkOpenGLState* ostate = win->GetState();
  vtkPBVRGL::SavedState saved(ostate);
  if (!I.Sums.Resolve)
    I.Sums.Resolve.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkPBVRResolveFS, ""));
  if (!I.Sums.Depth)
    I.Sums.Depth.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkPBVRDepthFS, ""));
  /* The mean over the scene, into the frame. */
  ostate->vtkglViewport(f.X0, f.Y0, f.Width, f.Height);
  ostate->vtkglDisable(GL_DEPTH_TEST);
  ostate->vtkglDepthMask(GL_FALSE);
  ostate->vtkglEnable(GL_BLEND);
  ostate->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  win->GetShaderCache()->ReadyShaderProgram(I.Sums.Resolve->Program);
  I.Sums.Sum->Activate();
  I.Sums.Resolve->Program->SetUniformi("sumImage", I.Sums.Sum->GetTextureUnit());
  I.Sums.Resolve->Program->SetUniformf("invPasses", 1.f / passes);
  I.Sums.Resolve->Render();
  /* The depth where the passes hit, and alpha 1 there (the colour stays):
   * opaque to the compositing of parallel images, as opaque geometry is. */
  ostate->vtkglDisable(GL_BLEND);
  ostate->vtkglEnable(GL_DEPTH_TEST);
  ostate->vtkglDepthFunc(GL_LESS);
  ostate->vtkglDepthMask(GL_TRUE);
  {
    vtkOpenGLState::ScopedglColorMask colorMaskSaver(ostate);
    ostate->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
    win->GetShaderCache()->ReadyShaderProgram(I.Sums.Depth->Program);
    I.Sums.DepthSum->Activate();
    I.Sums.Depth->Program->SetUniformi("sumImage", I.Sums.Sum->GetTextureUnit());
    I.Sums.Depth->Program->SetUniformi("depthSum", I.Sums.DepthSum->GetTextureUnit());
    I.Sums.Depth->Render();
    I.Sums.DepthSum->Deactivate();
  }
  I.Sums.Sum->Deactivate();
  vtkOpenGLCheckErrorMacro("failed after rendering PBVR particles");
}

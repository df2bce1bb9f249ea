// The OpenGL side of vtkPBVRParticleMapper: the lookup table's texture, the
// particle program, the passes drawn as GL points into float textures and
// summed on the GPU, and the selection passes.
#include "vtkPBVRParticleMapperInternals.h"
#include "vtkPBVRParticleShaders.h"

#include "vtkHardwareSelector.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"

#include <algorithm>
#include <cmath>

bool vtkPBVRParticleMapper::UpdateLookupTexture(vtkOpenGLRenderWindow* win)
{
  Internals::LookupTable& T = this->Impl->Lut;
  if (!this->UpdateLookupTable())
    return false;
  if (T.Texture && T.Texture->GetHandle() && T.TextureTime >= T.Time)
    return true;
  if (!T.Texture)
  {
    T.Texture = vtkPBVRGL::NewTexture(win);
    T.Texture->SetMinificationFilter(vtkTextureObject::Linear);
    T.Texture->SetMagnificationFilter(vtkTextureObject::Linear);
  }
  T.Texture->ReleaseGraphicsResources(win);
  const int size = static_cast<int>(T.Sampled.Bytes.size() / 4);
  if (!T.Texture->Create2DFromRaw(size, 1, 4, VTK_UNSIGNED_CHAR, T.Sampled.Bytes.data()))
  {
    vtkErrorMacro("Could not upload the lookup table as a texture.");
    return false;
  }
  T.TextureTime = T.Time;
  return true;
}

/* The lookup table's texture, resampled only when it changed, bound to the
 * particle program (withRange: its range and scale too); false without a
 * table. */
bool vtkPBVRParticleMapper::BindLookupTexture(
  vtkOpenGLRenderWindow* win, vtkShaderProgram* prog, bool withRange)
{
  Internals::LookupTable& T = this->Impl->Lut;
  if (!this->UpdateLookupTexture(win))
    return false;
  T.Texture->Activate();
  prog->SetUniformi("lut", T.Texture->GetTextureUnit());
  if (withRange)
  {
    float range[2];
    for (int k = 0; k < 2; k++)
      range[k] =
        static_cast<float>(T.Sampled.Log ? std::log10(T.Sampled.Range[k]) : T.Sampled.Range[k]);
    prog->SetUniform2f("lutRange", range);
    prog->SetUniformi("lutLog", T.Sampled.Log ? 1 : 0);
  }
  return true;
}

vtkShaderProgram* vtkPBVRParticleMapper::ReadyParticleProgram(
  vtkOpenGLRenderWindow* win, const Frame& f)
{
  vtkShaderProgram* prog =
    win->GetShaderCache()->ReadyShaderProgram(vtkPBVRParticleVS, vtkPBVRParticleFS, "");
  if (!prog)
  {
    vtkErrorMacro("The particle shader did not compile.");
    return nullptr;
  }
  prog->SetUniformMatrix("MCDCMatrix", f.MCDC);
  prog->SetUniformMatrix("MCVCMatrix", f.MCVC);
  prog->SetUniformMatrix("normalMatrix", f.Normals);
  prog->SetUniformi("seed", this->Seed);
  prog->SetUniformi("parallelProjection", f.Parallel ? 1 : 0);
  prog->SetUniformf("ambient", static_cast<float>(this->Ambient));
  prog->SetUniformf("diffuse", static_cast<float>(this->Diffuse));
  prog->SetUniformf("maxPointSize", this->Impl->MaxPointSize);
  return prog;
}

namespace
{
/* The particle program's attributes for block b. */
void BindBlock(vtkShaderProgram* prog, vtkPBVRParticleBlock& b, bool useLut, bool shading)
{
  b.VAO->Bind();
  b.VAO->AddAttributeArray(
    prog, b.PointBuffer, "vertexMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
  /* A block gathered for the lookup table has no colours; without the
   * table's texture (an error said why) it is drawn in colorIn's default. */
  const bool lutBlock = useLut && b.HasScalars;
  if (lutBlock)
    b.VAO->AddAttributeArray(
      prog, b.ScalarBuffer, "scalarIn", 0, sizeof(float), VTK_FLOAT, 1, false);
  else if (!b.HasScalars)
    b.VAO->AddAttributeArray(prog, b.ColorBuffer, "colorIn", 0, 4, VTK_UNSIGNED_CHAR, 4, true);
  prog->SetUniformi("useLut", lutBlock ? 1 : 0);
  if (b.HasNormals)
    b.VAO->AddAttributeArray(
      prog, b.NormalBuffer, "normalMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
  prog->SetUniformi("shading", shading && b.HasNormals ? 1 : 0);
}

/* Each level's particles of passes [r0, r1) of a bound block, at their side. */
vtkIdType DrawLevels(vtkShaderProgram* prog, const vtkPBVRParticleBlock& b, int r0, int r1,
  double pixelsAtUnitW)
{
  vtkIdType drawn = 0;
  for (const vtkPBVRParticleBlock::Level& level : b.Levels)
  {
    const vtkIdType first = level.Offsets[r0], count = level.Offsets[r1] - first;
    if (count == 0)
      continue;
    prog->SetUniformf("sidePixelsAtUnitW", static_cast<float>(level.Side * pixelsAtUnitW));
    glDrawArrays(GL_POINTS, static_cast<GLint>(first), static_cast<GLsizei>(count));
    drawn += count;
  }
  return drawn;
}
}

void vtkPBVRParticleMapper::Select(
  vtkRenderer* ren, vtkOpenGLRenderWindow* win, const Frame& f, int passes)
{
  /* Every particle of the passes, opaque, into the selector's frame,
   * depth-tested and depth-writing like opaque geometry. */
  Internals& I = *this->Impl;
  vtkHardwareSelector* selector = ren->GetSelector();
  vtkShaderProgram* prog = this->ReadyParticleProgram(win, f);
  if (!prog)
    return;
  const bool useLut = this->BindLookupTexture(win, prog, false);
  vtkPBVRGL::TextureGuard lutGuard{ useLut ? I.Lut.Texture.Get() : nullptr };
  vtkOpenGLState* ostate = win->GetState();
  vtkPBVRGL::SavedState saved(ostate);
  int pass = selector->GetCurrentPass();
  int mode = 1;
  if (pass == vtkHardwareSelector::POINT_ID_LOW24 || pass == vtkHardwareSelector::CELL_ID_LOW24)
    mode = 2;
  else if (pass == vtkHardwareSelector::POINT_ID_HIGH24 ||
    pass == vtkHardwareSelector::CELL_ID_HIGH24)
    mode = 3;
  glEnable(GL_PROGRAM_POINT_SIZE);
  prog->SetUniformi("mode", mode);
  prog->SetUniformi("roundUp", 1);
  prog->SetUniformi("useSceneDepth", 0);
  ostate->vtkglEnable(GL_DEPTH_TEST);
  ostate->vtkglDepthFunc(GL_LEQUAL);
  ostate->vtkglDepthMask(GL_TRUE);
  ostate->vtkglDisable(GL_BLEND);
  selector->BeginRenderProp();
  for (auto& b : I.Input.Blocks)
  {
    selector->UpdateMaximumPointId(b->Count);
    selector->UpdateMaximumCellId(b->Count);
    selector->RenderCompositeIndex(b->FlatIndex);
    prog->SetUniform3f("selectionColor", selector->GetPropColorValue());
    BindBlock(prog, *b, useLut, false);
    this->LastParticleCount += DrawLevels(prog, *b, 0, passes, f.PixelsAtUnitW);
    b->VAO->Release();
  }
  selector->EndRenderProp();
  glDisable(GL_PROGRAM_POINT_SIZE);
  this->LastPassCount = passes;
}

bool vtkPBVRParticleMapper::DrawPassesGL(vtkOpenGLRenderWindow* win, const Frame& f, int passes)
{
  this->SizePassImages(win, f.Width, f.Height);
  this->ClearSumsGL(win);
  const vtkIdType drawn = this->AddPassesGL(win, f, this->Impl->Input, passes);
  this->LastParticleCount += std::max<vtkIdType>(0, drawn);
  return drawn >= 0;
}

void vtkPBVRParticleMapper::ClearSumsGL(vtkOpenGLRenderWindow* win)
{
  vtkOpenGLState* ostate = win->GetState();
  vtkOpenGLState::ScopedglClearColor clearColor(ostate);
  ostate->PushFramebufferBindings();
  this->Impl->Sums.SumFBO->Bind(GL_DRAW_FRAMEBUFFER);
  ostate->vtkglClearColor(0.f, 0.f, 0.f, 0.f);
  ostate->vtkglClear(GL_COLOR_BUFFER_BIT);
  ostate->PopFramebufferBindings();
}

/* Passes 0 .. passes - 1 of in's blocks (their GL buffers uploaded) added
 * to the sums on the GPU, each added while the next is drawn; the
 * particles drawn, or -1 when the program did not compile. */
vtkIdType vtkPBVRParticleMapper::AddPassesGL(
  vtkOpenGLRenderWindow* win, const Frame& f, const vtkPBVRParticleInput& in, int passes)
{
  Internals& I = *this->Impl;
  vtkShaderProgram* prog = this->ReadyParticleProgram(win, f);
  if (!prog)
    return -1;
  const bool useLut = this->BindLookupTexture(win, prog, true);
  vtkPBVRGL::TextureGuard lutGuard{ useLut ? I.Lut.Texture.Get() : nullptr };
  vtkOpenGLState* ostate = win->GetState();
  vtkPBVRGL::SavedState saved(ostate);
  if (!I.GL.Accumulate)
    I.GL.Accumulate.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkPBVRAccumulateFS, ""));
  int depthOrigin[2] = { 0, 0 };
  vtkTextureObject* sceneDepth = this->SceneDepthTexture(win, f, depthOrigin);

  ostate->PushFramebufferBindings();
  glEnable(GL_PROGRAM_POINT_SIZE);
  ostate->vtkglViewport(0, 0, f.Width, f.Height);
  ostate->vtkglClearColor(0.f, 0.f, 0.f, 0.f); /* the pass images' misses */
  if (sceneDepth)
    sceneDepth->Activate();
  const int slots = Internals::GLPath::Slots, lag = slots - 1;
  vtkIdType drawn = 0;
  for (int r = 0; r < passes; r++)
  {
    drawn += this->DrawPassGL(win, prog, f, in, r, sceneDepth, depthOrigin, useLut);
    if (r >= lag)
      this->AccumulatePassGL(win, (r - lag) % slots);
  }
  for (int r = std::max(0, passes - lag); r < passes; r++)
    this->AccumulatePassGL(win, r % slots);
  if (sceneDepth)
    sceneDepth->Deactivate();
  glDisable(GL_PROGRAM_POINT_SIZE);
  ostate->PopFramebufferBindings();
  return drawn;
}

/* The frame-sized images: the ring of pass images and the sums, with their
 * framebuffers attached again when the size changed. */
void vtkPBVRParticleMapper::SizePassImages(vtkOpenGLRenderWindow* win, int w, int h)
{
  Internals& I = *this->Impl;
  Internals::GLPath& G = I.GL;
  for (int k = 0; k < Internals::GLPath::Slots; k++)
  {
    vtkPBVRGL::Size(G.PassColor[k], win, w, h, false);
    vtkPBVRGL::Size(G.PassDepth[k], win, w, h, true);
  }
  vtkPBVRGL::Size(I.Sums.Sum, win, w, h, false);
  vtkPBVRGL::Size(I.Sums.DepthSum, win, w, h, false);
  if (G.Width == w && G.Height == h)
    return;
  G.Width = w;
  G.Height = h;
  /* The textures were reallocated: attach them again. The framebuffer
   * skips an attachment of the texture object it already holds, so the
   * old ones are removed first (otherwise a resized view draws nothing). */
  vtkOpenGLState* ostate = win->GetState();
  ostate->PushFramebufferBindings();
  for (int k = 0; k < Internals::GLPath::Slots; k++)
  {
    G.PassFBO[k]->SetContext(win);
    G.PassFBO[k]->Bind();
    G.PassFBO[k]->RemoveColorAttachments(1);
    G.PassFBO[k]->RemoveDepthAttachment();
    G.PassFBO[k]->AddColorAttachment(0, G.PassColor[k]);
    G.PassFBO[k]->AddDepthAttachment(G.PassDepth[k]);
    G.PassFBO[k]->ActivateDrawBuffers(1);
  }
  I.Sums.SumFBO->SetContext(win);
  I.Sums.SumFBO->Bind();
  I.Sums.SumFBO->RemoveColorAttachments(2);
  I.Sums.SumFBO->AddColorAttachment(0, I.Sums.Sum);
  I.Sums.SumFBO->AddColorAttachment(1, I.Sums.DepthSum);
  I.Sums.SumFBO->ActivateDrawBuffers(2);
  ostate->PopFramebufferBindings();
}

/* The scene's depth as a texture: sampled where VTK keeps it (the window's
 * render framebuffer; origin: the tile's), otherwise copied from the frame
 * being drawn; null when it could not be read. */
vtkTextureObject* vtkPBVRParticleMapper::SceneDepthTexture(
  vtkOpenGLRenderWindow* win, const Frame& f, int origin[2])
{
  unsigned int frameFBO = 0, frameDrawBuffer = 0;
  win->GetState()->GetCurrentDrawFramebufferState(frameFBO, frameDrawBuffer);
  vtkOpenGLFramebufferObject* rfb = win->GetRenderFramebuffer();
  if (rfb && rfb->GetFBOIndex() == frameFBO && rfb->GetMultiSamples() <= 1 &&
    rfb->GetDepthAttachmentAsTextureObject())
  {
    origin[0] = f.X0;
    origin[1] = f.Y0;
    return rfb->GetDepthAttachmentAsTextureObject();
  }
  return this->ReadSceneDepth(win, f, false) ? this->Impl->GL.SceneDepth.Get() : nullptr;
}

/* Pass r into its slot of the ring: cleared, then every block's particles
 * of the pass, depth-tested against each other and the scene's depth; the
 * particles drawn. */
vtkIdType vtkPBVRParticleMapper::DrawPassGL(vtkOpenGLRenderWindow* win, vtkShaderProgram* prog,
  const Frame& f, const vtkPBVRParticleInput& in, int r, vtkTextureObject* sceneDepth,
  const int origin[2], bool useLut)
{
  Internals& I = *this->Impl;
  vtkOpenGLState* ostate = win->GetState();
  I.GL.PassFBO[r % Internals::GLPath::Slots]->Bind(GL_DRAW_FRAMEBUFFER);
  ostate->vtkglEnable(GL_DEPTH_TEST);
  ostate->vtkglDepthFunc(GL_LESS);
  ostate->vtkglDepthMask(GL_TRUE);
  ostate->vtkglDisable(GL_BLEND);
  ostate->vtkglClearDepth(1.0);
  ostate->vtkglClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  win->GetShaderCache()->ReadyShaderProgram(prog);
  prog->SetUniformi("mode", 0);
  prog->SetUniformi("roundUp", 0);
  prog->SetUniformi("useSceneDepth", sceneDepth ? 1 : 0);
  if (sceneDepth)
    prog->SetUniformi("sceneDepth", sceneDepth->GetTextureUnit());
  prog->SetUniform2i("sceneDepthOrigin", origin);
  vtkIdType drawn = 0;
  for (auto& b : in.Blocks)
  {
    BindBlock(prog, *b, useLut, this->Shading);
    drawn += DrawLevels(prog, *b, r, r + 1, f.PixelsAtUnitW);
    b->VAO->Release();
  }
  return drawn;
}

/* The pass image of a slot added to the sums (colour and hits, depth). */
void vtkPBVRParticleMapper::AccumulatePassGL(vtkOpenGLRenderWindow* win, int slot)
{
  Internals& I = *this->Impl;
  vtkOpenGLState* ostate = win->GetState();
  vtkTextureObject* color = I.GL.PassColor[slot];
  vtkTextureObject* depth = I.GL.PassDepth[slot];
  vtkOpenGLQuadHelper* quad = I.GL.Accumulate.get();
  I.Sums.SumFBO->Bind(GL_DRAW_FRAMEBUFFER);
  ostate->vtkglDisable(GL_DEPTH_TEST);
  ostate->vtkglDepthMask(GL_FALSE);
  ostate->vtkglEnable(GL_BLEND);
  ostate->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
  win->GetShaderCache()->ReadyShaderProgram(quad->Program);
  color->Activate();
  depth->Activate();
  quad->Program->SetUniformi("passImage", color->GetTextureUnit());
  quad->Program->SetUniformi("passDepth", depth->GetTextureUnit());
  quad->Render();
  depth->Deactivate();
  color->Deactivate();
}

// The OpenGL side of vtkPBVRParticleMapper: the particle program, the
// passes drawn as GL points into float textures and summed on the GPU, and
// the selection passes.
#include "vtkPBVRParticleMapperInternals.h"
#include "vtkPBVRParticleShaders.h"

#include "vtkHardwareSelector.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"

#include <algorithm>
#include <cmath>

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
  const bool useLut = this->UpdateLookupTexture(win);
  if (useLut)
  {
    I.Lut->Activate();
    prog->SetUniformi("lut", I.Lut->GetTextureUnit());
  }
  vtkPBVRGL::TextureGuard lutGuard{ useLut ? I.Lut.Get() : nullptr };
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
  for (auto& b : I.Blocks)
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
  Internals& I = *this->Impl;
  const int w = f.Width, h = f.Height;
  vtkShaderProgram* prog = this->ReadyParticleProgram(win, f);
  if (!prog)
    return false;
  /* The lookup table as a texture, resampled only when it changed. */
  const bool useLut = this->UpdateLookupTexture(win);
  if (useLut)
  {
    I.Lut->Activate();
    prog->SetUniformi("lut", I.Lut->GetTextureUnit());
    float range[2];
    for (int k = 0; k < 2; k++)
      range[k] = static_cast<float>(I.LutLog ? std::log10(I.LutRange[k]) : I.LutRange[k]);
    prog->SetUniform2f("lutRange", range);
    prog->SetUniformi("lutLog", I.LutLog ? 1 : 0);
  }
  vtkPBVRGL::TextureGuard lutGuard{ useLut ? I.Lut.Get() : nullptr };
  vtkOpenGLState* ostate = win->GetState();
  vtkPBVRGL::SavedState saved(ostate);

  /* Frame-sized images. */
  for (int k = 0; k < Internals::Slots; k++)
  {
    vtkPBVRGL::Size(I.PassColor[k], win, w, h, false);
    vtkPBVRGL::Size(I.PassDepth[k], win, w, h, true);
  }
  vtkPBVRGL::Size(I.Sum, win, w, h, false);
  vtkPBVRGL::Size(I.DepthSum, win, w, h, false);
  if (I.Width != w || I.Height != h)
  {
    I.Width = w;
    I.Height = h;
    /* The textures were reallocated: attach them again. The framebuffer
     * skips an attachment of the texture object it already holds, so the
     * old ones are removed first (otherwise a resized view draws nothing). */
    ostate->PushFramebufferBindings();
    for (int k = 0; k < Internals::Slots; k++)
    {
      I.PassFBO[k]->SetContext(win);
      I.PassFBO[k]->Bind();
      I.PassFBO[k]->RemoveColorAttachments(1);
      I.PassFBO[k]->RemoveDepthAttachment();
      I.PassFBO[k]->AddColorAttachment(0, I.PassColor[k]);
      I.PassFBO[k]->AddDepthAttachment(I.PassDepth[k]);
      I.PassFBO[k]->ActivateDrawBuffers(1);
    }
    I.SumFBO->SetContext(win);
    I.SumFBO->Bind();
    I.SumFBO->RemoveColorAttachments(2);
    I.SumFBO->AddColorAttachment(0, I.Sum);
    I.SumFBO->AddColorAttachment(1, I.DepthSum);
    I.SumFBO->ActivateDrawBuffers(2);
    ostate->PopFramebufferBindings();
  }
  if (!I.Accumulate)
    I.Accumulate.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkPBVRAccumulateFS, ""));

  /* The scene's depth: sampled where VTK keeps it (the window's render
   * framebuffer), otherwise copied from the frame being drawn. */
  unsigned int frameFBO = 0, frameDrawBuffer = 0;
  ostate->GetCurrentDrawFramebufferState(frameFBO, frameDrawBuffer);
  vtkTextureObject* sceneDepth = nullptr;
  int depthOrigin[2] = { 0, 0 };
  vtkOpenGLFramebufferObject* rfb = win->GetRenderFramebuffer();
  if (rfb && rfb->GetFBOIndex() == frameFBO && rfb->GetMultiSamples() <= 1 &&
    rfb->GetDepthAttachmentAsTextureObject())
  {
    sceneDepth = rfb->GetDepthAttachmentAsTextureObject();
    depthOrigin[0] = f.X0;
    depthOrigin[1] = f.Y0;
  }
  ostate->PushFramebufferBindings();
  if (!sceneDepth)
  {
    while (glGetError() != GL_NO_ERROR)
    {
    }
    ostate->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, frameFBO);
    vtkPBVRGL::Size(I.SceneDepth, win, w, h, true);
    I.SceneDepth->Activate();
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, f.X0, f.Y0, w, h);
    I.SceneDepth->Deactivate();
    if (glGetError() == GL_NO_ERROR)
      sceneDepth = I.SceneDepth;
    else
      vtkWarningMacro("Could not read the scene's depth: particles are not occluded by it.");
  }

  /* The passes. */
  glEnable(GL_PROGRAM_POINT_SIZE);
  I.SumFBO->Bind(GL_DRAW_FRAMEBUFFER);
  ostate->vtkglViewport(0, 0, w, h);
  ostate->vtkglClearColor(0.f, 0.f, 0.f, 0.f);
  ostate->vtkglClear(GL_COLOR_BUFFER_BIT);
  if (sceneDepth)
    sceneDepth->Activate();
  auto accumulate = [&](int slot) {
    I.SumFBO->Bind(GL_DRAW_FRAMEBUFFER);
    ostate->vtkglDisable(GL_DEPTH_TEST);
    ostate->vtkglDepthMask(GL_FALSE);
    ostate->vtkglEnable(GL_BLEND);
    ostate->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
    win->GetShaderCache()->ReadyShaderProgram(I.Accumulate->Program);
    I.PassColor[slot]->Activate();
    I.PassDepth[slot]->Activate();
    I.Accumulate->Program->SetUniformi("passImage", I.PassColor[slot]->GetTextureUnit());
    I.Accumulate->Program->SetUniformi("passDepth", I.PassDepth[slot]->GetTextureUnit());
    I.Accumulate->Render();
    I.PassDepth[slot]->Deactivate();
    I.PassColor[slot]->Deactivate();
  };
  const int lag = Internals::Slots - 1;
  for (int r = 0; r < passes; r++)
  {
    I.PassFBO[r % Internals::Slots]->Bind(GL_DRAW_FRAMEBUFFER);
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
    prog->SetUniform2i("sceneDepthOrigin", depthOrigin);
    for (auto& b : I.Blocks)
    {
      BindBlock(prog, *b, useLut, this->Shading);
      this->LastParticleCount += DrawLevels(prog, *b, r, r + 1, f.PixelsAtUnitW);
      b->VAO->Release();
    }
    if (r >= lag)
      accumulate((r - lag) % Internals::Slots);
  }
  for (int r = std::max(0, passes - lag); r < passes; r++)
    accumulate(r % Internals::Slots);
  if (sceneDepth)
    sceneDepth->Deactivate();
  glDisable(GL_PROGRAM_POINT_SIZE);
  ostate->PopFramebufferBindings();
  return true;
}

/* The particle mapper's private state, and the OpenGL helpers its two
 * sources share: vtkPBVRParticleMapper.cxx (the input, the choice of path,
 * the CPU path's adapter, the blend into the frame) and
 * vtkPBVRParticleMapperGL.cxx (the OpenGL passes and selection). */
#ifndef vtkPBVRParticleMapperInternals_h
#define vtkPBVRParticleMapperInternals_h

#include "vtkPBVRParticleBlocks.h"
#include "vtkPBVRParticleMapper.h"

#include "pbvr_splat.h"
#include "vtkPBVRPassCompositor.h"

#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkScalarsToColors.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <memory>
#include <string>
#include <vector>

namespace vtkPBVRGL
{
inline vtkSmartPointer<vtkTextureObject> NewTexture(vtkOpenGLRenderWindow* win)
{
  auto t = vtkSmartPointer<vtkTextureObject>::New();
  t->SetContext(win);
  t->SetMinificationFilter(vtkTextureObject::Nearest);
  t->SetMagnificationFilter(vtkTextureObject::Nearest);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  return t;
}

/* (Re)allocates a frame-sized texture. */
inline void Size(vtkSmartPointer<vtkTextureObject>& t, vtkOpenGLRenderWindow* win, int w, int h,
  bool depth)
{
  if (!t)
    t = NewTexture(win);
  if (static_cast<int>(t->GetWidth()) == w && static_cast<int>(t->GetHeight()) == h &&
    t->GetHandle())
    return;
  t->ReleaseGraphicsResources(win);
  if (depth)
    t->AllocateDepth(w, h, vtkTextureObject::Float32);
  else
    t->Allocate2D(w, h, 4, VTK_FLOAT);
}

/* Frees a texture unit on every way out. */
struct TextureGuard
{
  vtkTextureObject* Texture;
  ~TextureGuard()
  {
    if (this->Texture)
      this->Texture->Deactivate();
  }
};

/* OpenGL state the passes change, restored on every way out. */
struct SavedState
{
  vtkOpenGLState::ScopedglEnableDisable DepthTest, Blend;
  vtkOpenGLState::ScopedglDepthMask DepthMask;
  vtkOpenGLState::ScopedglDepthFunc DepthFunc;
  vtkOpenGLState::ScopedglViewport Viewport;
  vtkOpenGLState::ScopedglBlendFuncSeparate BlendFunc;
  vtkOpenGLState::ScopedglClearColor ClearColor;
  explicit SavedState(vtkOpenGLState* s)
    : DepthTest(s, GL_DEPTH_TEST)
    , Blend(s, GL_BLEND)
    , DepthMask(s)
    , DepthFunc(s)
    , Viewport(s)
    , BlendFunc(s)
    , ClearColor(s)
  {
  }
};
}

/* The view of one frame: VTK's key matrices (transposed, as OpenGL takes
 * them) and the tile's size and origin. */
struct vtkPBVRParticleMapper::Frame
{
  vtkNew<vtkMatrix4x4> MCDC, MCVC;
  vtkNew<vtkMatrix3x3> Normals;
  bool Parallel = false;
  double PixelsAtUnitW = 0.0; // a particle's side l times this / w_clip: pixels
  int Width = 0, Height = 0, X0 = 0, Y0 = 0;
};

struct vtkPBVRParticleMapper::Internals
{
  std::vector<std::unique_ptr<vtkPBVRParticleBlock>> Blocks;
  vtkMTimeType BlocksTime = 0;
  vtkDataObject* BlocksInput = nullptr;
  bool WarnedNoColors = false;
  // Frame-sized GPU images: a copy of the scene's depth (when it cannot be
  // sampled where it is), one pass (colour + depth) and the running sum.
  int Width = 0, Height = 0;
  // The pass images are a ring of Slots: pass r is added to the sum while
  // pass r + 1 is drawn, so the rasteriser is not waited for at every pass.
  static constexpr int Slots = 2;
  vtkSmartPointer<vtkTextureObject> SceneDepth, Sum, DepthSum, PassColor[Slots], PassDepth[Slots];
  vtkNew<vtkOpenGLFramebufferObject> PassFBO[Slots], SumFBO;
  std::unique_ptr<vtkOpenGLQuadHelper> Accumulate, Resolve, Depth;
  float MaxPointSize = 0.f;
  // The lookup table sampled over its range (LutSize RGBA entries), remade
  // when the table changes: a colour edit costs one frame, no upload.
  static constexpr int LutSize = 4096;
  std::vector<unsigned char> LutBytes;
  vtkMTimeType LutTime = 0;
  vtkScalarsToColors* LutTable = nullptr;
  double LutRange[2] = { 0.0, 1.0 };
  bool LutLog = false;
  vtkSmartPointer<vtkTextureObject> Lut; // LutBytes on the GPU
  vtkMTimeType LutTextureTime = 0;
  // The CPU path's images: the scene's depth read back, the sums.
  std::vector<float> HostDepth, HostSum, HostDepthSum;
  // Several ranks: which pixels this one shows, their passes composited.
  std::unique_ptr<vtkPBVRPassCompositor> Compositor;
  vtkPBVRPassCompositor* FrameRanks = nullptr; // this frame's: null where this rank draws alone
  bool WarnedTiles = false;
  struct Workspace
  {
    void operator()(pbvr_splat_workspace* ws) const { pbvr_splat_workspace_free(ws); }
  };
  std::unique_ptr<pbvr_splat_workspace, Workspace> Splat{ pbvr_splat_workspace_new() };
  std::string LoggedPath; // the choice logged (once per choice and reason)
  std::string Renderer;   // GL_RENDERER, read once per context

  /* The particles (the input changed). */
  void ReleaseBlocks()
  {
    for (auto& b : this->Blocks)
      b->ReleaseGL();
    this->Blocks.clear();
    this->BlocksTime = 0;
    this->BlocksInput = nullptr;
  }

  /* Everything on the GPU (the window goes). */
  void Release(vtkWindow* win)
  {
    for (auto& b : this->Blocks)
      b->ReleaseGL();
    for (int k = 0; k < Slots; k++)
      for (auto* t : { &this->PassColor[k], &this->PassDepth[k] })
      {
        if (*t)
          (*t)->ReleaseGraphicsResources(win);
        *t = nullptr;
      }
    for (auto* t : { &this->SceneDepth, &this->Sum, &this->DepthSum, &this->Lut })
    {
      if (*t)
        (*t)->ReleaseGraphicsResources(win);
      *t = nullptr;
    }
    for (int k = 0; k < Slots; k++)
      this->PassFBO[k]->ReleaseGraphicsResources(win);
    this->SumFBO->ReleaseGraphicsResources(win);
    for (auto* q : { &this->Accumulate, &this->Resolve, &this->Depth })
    {
      if (*q)
        (*q)->ReleaseGraphicsResources(win);
      q->reset();
    }
    this->LutTextureTime = 0;
    this->Width = this->Height = 0;
    this->Renderer.clear();
  }
};

#endif

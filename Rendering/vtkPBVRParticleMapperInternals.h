/* The particle mapper's private state, and the OpenGL helpers its sources
 * share: vtkPBVRParticleMapper.cxx (the settings, the input, the frame's
 * steps in Render, the choice of path, the lookup table),
 * vtkPBVRParticleMapperCPU.cxx (the CPU path's adapter to pbvr_splat),
 * vtkPBVRParticleMapperGL.cxx (the OpenGL passes and selection) and
 * vtkPBVRParticleMapperFrame.cxx (the scene's depth, the sums, and their
 * mean blended into the frame). */
#ifndef vtkPBVRParticleMapperInternals_h
#define vtkPBVRParticleMapperInternals_h

#include "vtkPBVRParticleBlocks.h"
#include "vtkPBVRParticleMapper.h"

#include "pbvr_splat.h"
#include "pbvr_view.h"
#include "vtkPBVRColorTable.h"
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
struct vtkPBVRParticleFrame
{
  vtkNew<vtkMatrix4x4> MCDC, MCVC;
  vtkNew<vtkMatrix3x3> Normals;
  bool Parallel = false;
  double PixelsAtUnitW = 0.0; // a particle's side l times this / w_clip: pixels
  int Width = 0, Height = 0, X0 = 0, Y0 = 0;
};

/* One pbvr_splat block a level of each of input's blocks, at the level's
 * side in this frame (vtkPBVRParticleMapperCPU.cxx). */
std::vector<pbvr_splat_block> vtkPBVRSplatBlocks(
  const vtkPBVRParticleInput& input, const vtkPBVRParticleFrame& f, bool useLut);

/* The mapper's state, by concern: where a change goes. */
struct vtkPBVRParticleMapper::Internals
{
  /* The input: its particle blocks (host arrays, and GL buffers once the
   * OpenGL path or a selection drew them), read again when it changes. */
  vtkPBVRParticleInput Input;

  /* The lookup table sampled over its range (vtkPBVRColorTable: Size RGBA
   * entries at the middles of equal steps), remade when the table changes
   * (a colour edit costs one frame, no upload); both paths read it, the
   * OpenGL path and selection as a texture. */
  struct LookupTable
  {
    vtkPBVRColorTable::Table Sampled;
    vtkScalarsToColors* Source = nullptr; // the table sampled (not owned)
    vtkMTimeType Time = 0;                // its time then
    vtkSmartPointer<vtkTextureObject> Texture;
    vtkMTimeType TextureTime = 0; // the sampling the texture holds
  } Lut;

  /* The OpenGL path: the pass images (colour + depth) and their
   * framebuffers, a ring of Slots: pass r is added to the sum while pass
   * r + 1 is drawn, so the rasteriser is not waited for at every pass; the
   * quad that adds a pass to the sum; a copy of the scene's depth (when it
   * cannot be sampled where VTK keeps it). */
  struct GLPath
  {
    static constexpr int Slots = 2;
    int Width = 0, Height = 0; // the size the framebuffers were attached at
    vtkSmartPointer<vtkTextureObject> PassColor[Slots], PassDepth[Slots], SceneDepth;
    vtkNew<vtkOpenGLFramebufferObject> PassFBO[Slots];
    std::unique_ptr<vtkOpenGLQuadHelper> Accumulate;
  } GL;

  /* The CPU path: the splatter's pass images kept between frames, and the
   * scene's depth read back (also under several ranks on the OpenGL path). */
  struct CPUPath
  {
    struct Workspace
    {
      void operator()(pbvr_splat_workspace* ws) const { pbvr_splat_workspace_free(ws); }
    };
    std::unique_ptr<pbvr_splat_workspace, Workspace> Splat{ pbvr_splat_workspace_new() };
    std::vector<float> SceneDepth;
  } CPU;

  /* The frame's accumulation, both paths: the sums of colour and hits and
   * of depth on the GPU (the OpenGL passes add into them through the
   * framebuffer; the CPU's sums are uploaded into them), their host copies,
   * and the two quads that blend the mean into the frame. */
  struct Accumulation
  {
    vtkSmartPointer<vtkTextureObject> Sum, DepthSum;
    vtkNew<vtkOpenGLFramebufferObject> SumFBO;
    std::vector<float> HostSum, HostDepthSum;
    std::unique_ptr<vtkOpenGLQuadHelper> Resolve, Depth;
  } Sums;

  /* Progressive passes: the still frame's exact sums (on the OpenGL path,
   * the GPU's sums read back for the noise), the scene's grey behind, what
   * they were drawn for (Key), how far they got; the frame's path, and on
   * the CPU its view. */
  struct Refinement
  {
    vtkPBVRParticleMapper::PassSource Source;
    std::vector<const void*> Continued; /* the leaves of the particles Source goes on with (empty: any) */
    int Path = 0;
    pbvr_splat_view View;
    bool UseLut = false;
    std::vector<uint64_t> Exact; /* PBVR_SPLAT_EXACT a pixel */
    std::vector<float> WholeSum, WholeDepthSum; /* the OpenGL path under several ranks: the sums before the shown pixels were kept */
    std::vector<float> SceneGrey;
    std::vector<double> Key; /* empty: no frame to go on from */
    int Passes = 0;
    double PerPass = 1.0;        /* particles a pass (the input's) */
    int StepChunk = 1;           /* the passes of a chunk in steps (PaceChunks) */
    int Count = 0;               /* refinements started */
    std::vector<double> History; /* each frame of this one: its passes, its noise left */
    double Noise = -1.0;
    bool Refining = false, Failed = false;
    /* Region by region (the CPU path): the tiles still open and their
     * pixels (empty: all), each pixel's passes (empty while all are open),
     * the particles' largest side seen, the region the source samples for. */
    bool ByRegion = false;
    std::vector<unsigned char> OpenTiles, Open;
    std::vector<int32_t> PixelPasses;
    float SideAtUnitW = 0.0f;
    pbvr_screen_region Region;
  } Refine;
  bool Interactive = false; /* the frame is drawn while the camera moves */

  /* Several ranks: which pixels this one shows, their passes composited. */
  struct Ranks
  {
    std::unique_ptr<vtkPBVRPassCompositor> Compositor;
    vtkPBVRPassCompositor* Frame = nullptr; // this frame's: null where this rank draws alone
    bool WarnedTiles = false;
  } Ranks;

  /* The context and the choice of path. */
  float MaxPointSize = 0.f;
  std::string Renderer;   // GL_RENDERER, read once per context
  std::string LoggedPath; // the choice logged (once per choice and reason)

  /* Everything on the GPU (the window goes). */
  void Release(vtkWindow* win)
  {
    for (auto& b : this->Input.Blocks)
      b->ReleaseGL();
    for (int k = 0; k < GLPath::Slots; k++)
      for (auto* t : { &this->GL.PassColor[k], &this->GL.PassDepth[k] })
        ReleaseTexture(*t, win);
    for (auto* t : { &this->GL.SceneDepth, &this->Sums.Sum, &this->Sums.DepthSum, &this->Lut.Texture })
      ReleaseTexture(*t, win);
    for (int k = 0; k < GLPath::Slots; k++)
      this->GL.PassFBO[k]->ReleaseGraphicsResources(win);
    this->Sums.SumFBO->ReleaseGraphicsResources(win);
    for (auto* q : { &this->GL.Accumulate, &this->Sums.Resolve, &this->Sums.Depth })
    {
      if (*q)
        (*q)->ReleaseGraphicsResources(win);
      q->reset();
    }
    this->Lut.TextureTime = 0;
    this->GL.Width = this->GL.Height = 0;
    this->Renderer.clear();
  }

private:
  static void ReleaseTexture(vtkSmartPointer<vtkTextureObject>& t, vtkWindow* win)
  {
    if (t)
      t->ReleaseGraphicsResources(win);
    t = nullptr;
  }
};

#endif

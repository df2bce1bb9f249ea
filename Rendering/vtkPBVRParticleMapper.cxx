#include "vtkPBVRParticleMapper.h"
#include "vtkPBVRParticleBlocks.h"
#include "vtkPBVRParticleShaders.h"

#include "pbvr_splat.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkHardwareSelector.h"
#include "vtkInformation.h"
#include "vtkLogger.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLError.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRenderer.h"
#include "vtkScalarsToColors.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkPBVRParticleMapper);

namespace
{
vtkSmartPointer<vtkTextureObject> NewTexture(vtkOpenGLRenderWindow* win)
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
void Size(vtkSmartPointer<vtkTextureObject>& t, vtkOpenGLRenderWindow* win, int w, int h,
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

/* Software OpenGL: the renderer strings of Mesa's CPU drivers (and
 * Windows' fallback). */
bool SoftwareOpenGL(std::string* renderer)
{
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  *renderer = r ? r : "";
  for (const char* soft : { "llvmpipe", "softpipe", "Software Rasterizer", "swrast", "SWR",
         "GDI Generic", "Microsoft Basic Render" })
    if (renderer->find(soft) != std::string::npos)
      return true;
  return false;
}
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
  struct Workspace
  {
    void operator()(pbvr_splat_workspace* ws) const { pbvr_splat_workspace_free(ws); }
  };
  std::unique_ptr<pbvr_splat_workspace, Workspace> Splat{ pbvr_splat_workspace_new() };
  std::string LoggedPath; // the choice logged (once per choice and reason)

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
  }
};

vtkPBVRParticleMapper::vtkPBVRParticleMapper()
  : Impl(new Internals)
{
}

vtkPBVRParticleMapper::~vtkPBVRParticleMapper()
{
  this->SetLookupTable(nullptr);
  this->SetColorArrayName(nullptr);
}

vtkCxxSetObjectMacro(vtkPBVRParticleMapper, LookupTable, vtkScalarsToColors);

const char* vtkPBVRParticleMapper::GetLastRenderPathName() const
{
  return this->LastRenderPath == CPU ? "CPU" : this->LastRenderPath == OPENGL ? "OpenGL" : "none";
}

int vtkPBVRParticleMapper::FillInputPortInformation(int, vtkInformation* info)
{
  // vtkPolyData or a composite dataset of them; any other data object (the
  // empty placeholder a ParaView client holds while the server renders) is
  // drawn as no particles.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
  return 1;
}

namespace
{
/* The particle blocks of the input: (polydata, flat index) of every leaf. */
std::vector<std::pair<vtkPolyData*, unsigned int>> Leaves(vtkDataObject* input)
{
  std::vector<std::pair<vtkPolyData*, unsigned int>> leaves;
  if (auto pd = vtkPolyData::SafeDownCast(input))
    leaves.emplace_back(pd, 0u);
  else if (auto cd = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(cd->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
      if (auto leaf = vtkPolyData::SafeDownCast(it->GetCurrentDataObject()))
        leaves.emplace_back(leaf, it->GetCurrentFlatIndex());
  }
  return leaves;
}

vtkDataObject* UpdatedInput(vtkAlgorithm* mapper)
{
  if (mapper->GetNumberOfInputConnections(0) < 1)
    return nullptr;
  mapper->GetInputAlgorithm(0, 0)->Update(mapper->GetInputConnection(0, 0)->GetIndex());
  return mapper->GetInputDataObject(0, 0);
}
}

double* vtkPBVRParticleMapper::GetBounds()
{
  vtkMath::UninitializeBounds(this->Bounds);
  for (auto& leaf : Leaves(UpdatedInput(this)))
  {
    if (leaf.first->GetNumberOfPoints() == 0)
      continue;
    /* From the points' value ranges: the filter hands them over with the
     * array, so this costs nothing (the data set's own bounds are a scan of
     * every point, 0.3 s per 10 million). */
    double b[6];
    vtkDataArray* xyz = leaf.first->GetPoints()->GetData();
    for (int c = 0; c < 3; c++)
      xyz->GetRange(b + 2 * c, c);
    if (!vtkMath::AreBoundsInitialized(this->Bounds))
      std::copy(b, b + 6, this->Bounds);
    for (int i = 0; i < 3; i++)
    {
      this->Bounds[2 * i] = std::min(this->Bounds[2 * i], b[2 * i]);
      this->Bounds[2 * i + 1] = std::max(this->Bounds[2 * i + 1], b[2 * i + 1]);
    }
  }
  return this->Bounds;
}

bool vtkPBVRParticleMapper::UpdateLookupTable()
{
  Internals& I = *this->Impl;
  vtkScalarsToColors* lut = this->LookupTable;
  if (!lut)
    return false;
  if (!I.LutBytes.empty() && I.LutTable == lut && I.LutTime >= lut->GetMTime())
    return true;
  const double* range = lut->GetRange();
  I.LutLog = lut->UsingLogScale() && range[0] > 0.0 && range[1] > 0.0;
  I.LutRange[0] = range[0];
  I.LutRange[1] = range[1];
  /* Entry k is the colour at the middle of the k-th of LutSize equal steps
   * of the range (in log10 when the table is logarithmic). */
  vtkNew<vtkDoubleArray> values;
  values->SetNumberOfTuples(Internals::LutSize);
  for (int k = 0; k < Internals::LutSize; k++)
  {
    const double t = (k + 0.5) / Internals::LutSize;
    values->SetValue(k, I.LutLog
        ? std::pow(10.0, std::log10(range[0]) + t * (std::log10(range[1]) - std::log10(range[0])))
        : range[0] + t * (range[1] - range[0]));
  }
  vtkSmartPointer<vtkUnsignedCharArray> rgba =
    vtk::TakeSmartPointer(lut->MapScalars(values, VTK_COLOR_MODE_MAP_SCALARS, -1, VTK_RGBA));
  const unsigned char* p = rgba->GetPointer(0);
  I.LutBytes.assign(p, p + 4 * Internals::LutSize);
  I.LutTable = lut;
  I.LutTime = lut->GetMTime();
  return true;
}

bool vtkPBVRParticleMapper::UpdateLookupTexture(vtkOpenGLRenderWindow* win)
{
  Internals& I = *this->Impl;
  if (!this->UpdateLookupTable())
    return false;
  if (I.Lut && I.Lut->GetHandle() && I.LutTextureTime >= I.LutTime)
    return true;
  if (!I.Lut)
  {
    I.Lut = NewTexture(win);
    I.Lut->SetMinificationFilter(vtkTextureObject::Linear);
    I.Lut->SetMagnificationFilter(vtkTextureObject::Linear);
  }
  I.Lut->ReleaseGraphicsResources(win);
  if (!I.Lut->Create2DFromRaw(Internals::LutSize, 1, 4, VTK_UNSIGNED_CHAR, I.LutBytes.data()))
  {
    vtkErrorMacro("Could not upload the lookup table as a texture.");
    return false;
  }
  I.LutTextureTime = I.LutTime;
  return true;
}

void vtkPBVRParticleMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  this->Impl->Release(win);
}

int vtkPBVRParticleMapper::ChoosePath(vtkOpenGLRenderWindow*)
{
  Internals& I = *this->Impl;
  int path = this->RenderPath;
  std::string why = "RenderPath";
  if (path == AUTOMATIC)
  {
    const char* env = std::getenv("PBVR_RENDER_PATH");
    std::string e = env ? env : "";
    if (e == "cpu" || e == "CPU")
    {
      path = CPU;
      why = "PBVR_RENDER_PATH=" + e;
    }
    else if (e == "gl" || e == "GL" || e == "opengl" || e == "OpenGL")
    {
      path = OPENGL;
      why = "PBVR_RENDER_PATH=" + e;
    }
    else
    {
      if (!e.empty() && e != "auto" && I.LoggedPath.empty())
        vtkWarningMacro("PBVR_RENDER_PATH=" << e << " is not auto, gl or cpu: ignored.");
      std::string renderer;
      path = SoftwareOpenGL(&renderer) ? CPU : OPENGL;
      why = "the OpenGL renderer is \"" + renderer + "\"";
    }
  }
  const std::string line =
    std::string(path == CPU ? "CPU" : "OpenGL") + " particle passes (" + why + ")";
  if (line != I.LoggedPath)
  {
    vtkVLog(vtkLogger::VERBOSITY_TRACE, "vtkPBVRParticleMapper: " << line);
    I.LoggedPath = line;
  }
  return path;
}

void vtkPBVRParticleMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  auto win = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!win)
  {
    vtkErrorMacro("vtkPBVRParticleMapper needs an OpenGL render window.");
    return;
  }
  vtkDataObject* input = UpdatedInput(this);
  Internals& I = *this->Impl;
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();

  /* Blocks: read again when the input changed. */
  auto leaves = Leaves(input);
  bool same = input == I.BlocksInput && input && input->GetMTime() <= I.BlocksTime &&
    leaves.size() == I.Blocks.size();
  const std::string scalarsName = this->ColorArrayName ? this->ColorArrayName : "";
  const bool mapScalars = this->LookupTable != nullptr;
  for (size_t i = 0; same && i < leaves.size(); i++)
    same = I.Blocks[i]->Data == leaves[i].first &&
      leaves[i].first->GetMTime() <= I.Blocks[i]->GatherTime &&
      I.Blocks[i]->ScalarsName == scalarsName &&
      I.Blocks[i]->HasScalars == (mapScalars && vtkPBVRColorScalars(leaves[i].first, scalarsName));
  this->LastUploadSeconds = 0.0;
  if (!same)
  {
    I.ReleaseBlocks();
    for (auto& leaf : leaves)
    {
      if (leaf.first->GetNumberOfPoints() == 0)
        continue;
      auto b = std::make_unique<vtkPBVRParticleBlock>();
      b->FlatIndex = leaf.second;
      if (!b->Gather(leaf.first, scalarsName, mapScalars, I.WarnedNoColors, this))
      {
        I.ReleaseBlocks();
        return;
      }
      I.Blocks.push_back(std::move(b));
    }
    I.BlocksInput = input;
    I.BlocksTime = input ? input->GetMTime() : 0;
  }
  this->LastPassCount = 0;
  this->LastParticleCount = 0;
  if (I.Blocks.empty())
    return;

  /* Passes to draw. */
  int R = 0;
  for (auto& b : I.Blocks)
    R = R == 0 ? b->RepeatLevel() : std::min(R, b->RepeatLevel());
  vtkHardwareSelector* selector = ren->GetSelector();
  bool interactive = !selector && win->GetDesiredUpdateRate() >= 1.0;
  int passes = R;
  if (interactive)
    passes = this->InteractiveRepeatLevel > 0 ? this->InteractiveRepeatLevel : R / 16;
  else if (this->RepeatLevel > 0)
    passes = this->RepeatLevel;
  passes = std::max(1, std::min(passes, R));

  Frame f;
  ren->GetTiledSizeAndOrigin(&f.Width, &f.Height, &f.X0, &f.Y0);
  if (f.Width < 1 || f.Height < 1)
    return;

  /* Matrices: model (the volume's matrix) to world to view to clip. */
  auto cam = vtkOpenGLCamera::SafeDownCast(ren->GetActiveCamera());
  vtkMatrix4x4 *wcvc, *vcdc, *wcdc;
  vtkMatrix3x3* wcvcNormals;
  cam->GetKeyMatrices(ren, wcvc, wcvcNormals, vcdc, wcdc);
  vtkNew<vtkMatrix4x4> mcwc;
  vtkMatrix4x4::Transpose(vol->GetMatrix(), mcwc); // VTK's key matrices are transposed
  vtkMatrix4x4::Multiply4x4(mcwc, wcdc, f.MCDC);
  vtkMatrix4x4::Multiply4x4(mcwc, wcvc, f.MCVC);
  vtkNew<vtkMatrix3x3> m3;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      m3->SetElement(i, j, vol->GetMatrix()->GetElement(i, j));
  double modelScale = std::cbrt(std::fabs(m3->Determinant()));
  m3->Invert();
  vtkMatrix3x3::Multiply3x3(m3, wcvcNormals, f.Normals);
  f.Parallel = cam->GetParallelProjection() != 0;
  f.PixelsAtUnitW = vcdc->GetElement(1, 1) * 0.5 * f.Height * modelScale;
  if (I.MaxPointSize <= 0.f)
  {
    float range[2] = { 1.f, 1.f };
    glGetFloatv(GL_ALIASED_POINT_SIZE_RANGE, range);
    I.MaxPointSize = range[1];
  }

  const int path = selector ? OPENGL : this->ChoosePath(win);
  bool uploading = false;
  for (auto& b : I.Blocks)
    uploading = uploading || (path == OPENGL && !b->Uploaded);
  for (auto& b : I.Blocks)
    if (uploading && !b->UploadGL())
    {
      vtkErrorMacro("Could not upload " << b->Count << " particles to the GPU.");
      I.ReleaseBlocks();
      return;
    }
  if (!same || uploading)
  {
    timer->StopTimer();
    this->LastUploadSeconds = timer->GetElapsedTime();
  }

  if (selector)
  {
    this->Select(ren, win, f, passes);
    return;
  }
  if (!(path == CPU ? this->DrawPassesCPU(win, f, passes) : this->DrawPassesGL(win, f, passes)))
    return;
  this->Resolve(win, f, passes);
  glFinish();
  timer->StopTimer();
  this->LastRenderPath = path;
  this->LastPassCount = passes;
  this->LastRenderSeconds = timer->GetElapsedTime();
  this->TimeToDraw = this->LastRenderSeconds;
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

/* The particle program's attributes for block b. */
void BindBlock(vtkShaderProgram* prog, vtkPBVRParticleBlock& b, bool useLut, bool shading,
  double pixelsAtUnitW)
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
  prog->SetUniformf("sidePixelsAtUnitW", static_cast<float>(b.Side * pixelsAtUnitW));
  prog->SetUniformi("shading", shading && b.HasNormals ? 1 : 0);
}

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
  TextureGuard lutGuard{ useLut ? I.Lut.Get() : nullptr };
  vtkOpenGLState* ostate = win->GetState();
  SavedState saved(ostate);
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
    const vtkIdType count = b->Offsets[passes];
    selector->UpdateMaximumPointId(count);
    selector->UpdateMaximumCellId(count);
    selector->RenderCompositeIndex(b->FlatIndex);
    prog->SetUniform3f("selectionColor", selector->GetPropColorValue());
    BindBlock(prog, *b, useLut, false, f.PixelsAtUnitW);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(count));
    b->VAO->Release();
    this->LastParticleCount += count;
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
  TextureGuard lutGuard{ useLut ? I.Lut.Get() : nullptr };
  vtkOpenGLState* ostate = win->GetState();
  SavedState saved(ostate);

  /* Frame-sized images. */
  for (int k = 0; k < Internals::Slots; k++)
  {
    Size(I.PassColor[k], win, w, h, false);
    Size(I.PassDepth[k], win, w, h, true);
  }
  Size(I.Sum, win, w, h, false);
  Size(I.DepthSum, win, w, h, false);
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
    Size(I.SceneDepth, win, w, h, true);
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
      vtkIdType first = b->Offsets[r], count = b->Offsets[r + 1] - first;
      if (count == 0)
        continue;
      BindBlock(prog, *b, useLut, this->Shading, f.PixelsAtUnitW);
      glDrawArrays(GL_POINTS, static_cast<GLint>(first), static_cast<GLsizei>(count));
      b->VAO->Release();
      this->LastParticleCount += count;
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

bool vtkPBVRParticleMapper::DrawPassesCPU(vtkOpenGLRenderWindow* win, const Frame& f, int passes)
{
  Internals& I = *this->Impl;
  const int w = f.Width, h = f.Height;
  const size_t pixels = static_cast<size_t>(w) * h;
  vtkOpenGLState* ostate = win->GetState();

  /* The scene's depth, read back once. */
  unsigned int frameFBO = 0, frameDrawBuffer = 0;
  ostate->GetCurrentDrawFramebufferState(frameFBO, frameDrawBuffer);
  I.HostDepth.resize(pixels);
  ostate->PushFramebufferBindings();
  while (glGetError() != GL_NO_ERROR)
  {
  }
  ostate->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, frameFBO);
  ostate->vtkglPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(f.X0, f.Y0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, I.HostDepth.data());
  const bool haveDepth = glGetError() == GL_NO_ERROR;
  ostate->PopFramebufferBindings();
  if (!haveDepth)
    vtkWarningMacro("Could not read the scene's depth: particles are not occluded by it.");

  /* The view, as the vertex shader takes it (GLSL's matrices are the
   * transposes of VTK's key matrices). */
  pbvr_splat_view view;
  std::memset(&view, 0, sizeof view);
  view.width = w;
  view.height = h;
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
  view.seed = this->Seed;
  view.shading = this->Shading ? 1 : 0;
  view.ambient = static_cast<float>(this->Ambient);
  view.diffuse = static_cast<float>(this->Diffuse);
  view.max_side = static_cast<int>(I.MaxPointSize);
  view.scene_depth = haveDepth ? I.HostDepth.data() : nullptr;
  const bool useLut = this->UpdateLookupTable();
  if (useLut)
  {
    view.lut = I.LutBytes.data();
    view.lut_size = Internals::LutSize;
    for (int k = 0; k < 2; k++)
      view.lut_range[k] = I.LutLog ? std::log10(I.LutRange[k]) : I.LutRange[k];
    view.lut_log = I.LutLog ? 1 : 0;
  }
  std::vector<pbvr_splat_block> blocks;
  for (auto& b : I.Blocks)
  {
    pbvr_splat_block sb;
    std::memset(&sb, 0, sizeof sb);
    sb.xyz = b->Points.Data;
    sb.scalar = useLut && b->HasScalars ? b->Scalars.Data : nullptr;
    sb.rgb = !b->HasScalars && !b->Rgb.empty() ? b->Rgb.data() : nullptr;
    sb.rgb_components = 3;
    sb.normal = b->HasNormals ? b->Normals.Data : nullptr;
    sb.offsets = b->Offsets.data();
    sb.R = b->RepeatLevel();
    sb.side_at_unit_w = static_cast<float>(b->Side * f.PixelsAtUnitW);
    blocks.push_back(sb);
  }
  I.HostSum.resize(4 * pixels);
  I.HostDepthSum.resize(pixels);
  int64_t drawn = 0;
  if (pbvr_splat(I.Splat.get(), &view, blocks.data(), static_cast<int>(blocks.size()), passes,
        this->NumberOfThreads, I.HostSum.data(), I.HostDepthSum.data(), &drawn) != 0)
  {
    vtkErrorMacro("Out of memory for the CPU's pass images (" << w << " x " << h << ").");
    return false;
  }
  this->LastParticleCount = drawn;

  /* The sums into the textures the resolve reads. */
  Size(I.Sum, win, w, h, false);
  Size(I.DepthSum, win, w, h, false);
  ostate->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  I.Sum->Activate();
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, I.HostSum.data());
  I.Sum->Deactivate();
  I.DepthSum->Activate();
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_FLOAT, I.HostDepthSum.data());
  I.DepthSum->Deactivate();
  return true;
}

void vtkPBVRParticleMapper::Resolve(vtkOpenGLRenderWindow* win, const Frame& f, int passes)
{
  Internals& I = *this->Impl;
  vtkOpenGLState* ostate = win->GetState();
  SavedState saved(ostate);
  if (!I.Resolve)
    I.Resolve.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkPBVRResolveFS, ""));
  if (!I.Depth)
    I.Depth.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkPBVRDepthFS, ""));
  /* The mean over the scene, into the frame. */
  ostate->vtkglViewport(f.X0, f.Y0, f.Width, f.Height);
  ostate->vtkglDisable(GL_DEPTH_TEST);
  ostate->vtkglDepthMask(GL_FALSE);
  ostate->vtkglEnable(GL_BLEND);
  ostate->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  win->GetShaderCache()->ReadyShaderProgram(I.Resolve->Program);
  I.Sum->Activate();
  I.Resolve->Program->SetUniformi("sumImage", I.Sum->GetTextureUnit());
  I.Resolve->Program->SetUniformf("invPasses", 1.f / passes);
  I.Resolve->Render();
  /* The depth where the passes hit, and alpha 1 there (the colour stays):
   * opaque to the compositing of parallel images, as opaque geometry is. */
  ostate->vtkglDisable(GL_BLEND);
  ostate->vtkglEnable(GL_DEPTH_TEST);
  ostate->vtkglDepthFunc(GL_LESS);
  ostate->vtkglDepthMask(GL_TRUE);
  {
    vtkOpenGLState::ScopedglColorMask colorMaskSaver(ostate);
    ostate->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
    win->GetShaderCache()->ReadyShaderProgram(I.Depth->Program);
    I.DepthSum->Activate();
    I.Depth->Program->SetUniformi("sumImage", I.Sum->GetTextureUnit());
    I.Depth->Program->SetUniformi("depthSum", I.DepthSum->GetTextureUnit());
    I.Depth->Render();
    I.DepthSum->Deactivate();
  }
  I.Sum->Deactivate();
  vtkOpenGLCheckErrorMacro("failed after rendering PBVR particles");
}

void vtkPBVRParticleMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RepeatLevel: " << this->RepeatLevel << "\n"
     << indent << "InteractiveRepeatLevel: " << this->InteractiveRepeatLevel << "\n"
     << indent << "Shading: " << this->Shading << "\n"
     << indent << "Ambient: " << this->Ambient << "\n"
     << indent << "Diffuse: " << this->Diffuse << "\n"
     << indent << "Seed: " << this->Seed << "\n"
     << indent << "RenderPath: " << this->RenderPath << "\n"
     << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n"
     << indent << "LastRenderPath: " << this->GetLastRenderPathName() << "\n";
}

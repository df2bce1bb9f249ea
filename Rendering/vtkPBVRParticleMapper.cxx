// vtkPBVRParticleMapper: its input, the choice of path, the CPU path's
// adapter to pbvr_splat, and the blend of the passes' mean into the frame
// (the OpenGL passes and selection: vtkPBVRParticleMapperGL.cxx).
#include "vtkPBVRParticleMapperInternals.h"
#include "vtkPBVRParticleShaders.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkHardwareSelector.h"
#include "vtkInformation.h"
#include "vtkLogger.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLError.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>

vtkStandardNewMacro(vtkPBVRParticleMapper);

namespace
{
/* Software OpenGL: the renderer strings of Mesa's CPU drivers (and
 * Windows' fallback). */
bool SoftwareOpenGL(const std::string& renderer)
{
  for (const char* soft : { "llvmpipe", "softpipe", "Software Rasterizer", "swrast", "SWR",
         "GDI Generic", "Microsoft Basic Render" })
    if (renderer.find(soft) != std::string::npos)
      return true;
  return false;
}
}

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

void vtkPBVRParticleMapper::SetController(vtkMultiProcessController* c)
{
  const bool several = c && c->GetNumberOfProcesses() > 1;
  if (several == (this->Impl->Compositor != nullptr))
    return;
  this->Impl->Compositor.reset(several ? new vtkPBVRPassCompositor(c) : nullptr);
  this->Modified();
}

vtkIdType vtkPBVRParticleMapper::GetHeldParticleCount() const
{
  vtkIdType n = 0;
  for (const auto& b : this->Impl->Blocks)
    n += b->Count;
  return n;
}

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
  if (vtkMath::AreBoundsInitialized(this->ParticleBounds))
    std::copy(this->ParticleBounds, this->ParticleBounds + 6, this->Bounds);
  else
    ComputeParticleBounds(UpdatedInput(this), this->Bounds);
  return this->Bounds;
}

void vtkPBVRParticleMapper::ComputeParticleBounds(vtkDataObject* particles, double bounds[6])
{
  vtkMath::UninitializeBounds(bounds);
  for (auto& leaf : Leaves(particles))
  {
    if (leaf.first->GetNumberOfPoints() == 0 || !leaf.first->GetPoints())
      continue;
    /* From the points' value ranges: the filter hands them over with the
     * array, so this costs nothing (the data set's own bounds are a scan of
     * every point, 0.3 s per 10 million). */
    double b[6];
    vtkDataArray* xyz = leaf.first->GetPoints()->GetData();
    for (int c = 0; c < 3; c++)
      xyz->GetRange(b + 2 * c, c);
    if (!vtkMath::AreBoundsInitialized(bounds))
      std::copy(b, b + 6, bounds);
    for (int i = 0; i < 3; i++)
    {
      bounds[2 * i] = std::min(bounds[2 * i], b[2 * i]);
      bounds[2 * i + 1] = std::max(bounds[2 * i + 1], b[2 * i + 1]);
    }
  }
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
    I.Lut = vtkPBVRGL::NewTexture(win);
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

int vtkPBVRParticleMapper::ChoosePath()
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
      if (I.Renderer.empty())
      {
        const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        I.Renderer = r && *r ? r : "unknown";
      }
      path = SoftwareOpenGL(I.Renderer) ? CPU : OPENGL;
      why = "the OpenGL renderer is \"" + I.Renderer + "\"";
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

  /* Passes to draw. */
  int R = 0;
  for (auto& b : I.Blocks)
    R = R == 0 ? b->RepeatLevel() : std::min(R, b->RepeatLevel());
  vtkHardwareSelector* selector = ren->GetSelector();
  bool interactive = !selector && win->GetDesiredUpdateRate() >= 1.0;
  Frame f;
  ren->GetTiledSizeAndOrigin(&f.Width, &f.Height, &f.X0, &f.Y0);
  /* Several ranks: every rank draws the frame, with the same passes, even
   * one without particles (a selection is drawn by each alone), on images
   * of the same size (a tile display's ranks draw their own tiles: each
   * then draws alone). */
  vtkPBVRPassCompositor* ranks = selector ? nullptr : I.Compositor.get();
  if (ranks)
  {
    int mine[4] = { I.Blocks.empty() ? INT_MAX : R, interactive ? 0 : 1, f.Width * f.Height,
      -f.Width * f.Height },
        all[4];
    ranks->GetController()->AllReduce(mine, all, 4, vtkCommunicator::MIN_OP);
    if (all[2] != -all[3])
    {
      if (!I.WarnedTiles)
        vtkWarningMacro("The ranks draw images of different sizes (a tile display): each draws "
                        "its own particles alone, without compositing or the rank that shows "
                        "each pixel.");
      I.WarnedTiles = true;
      ranks = nullptr;
    }
    else if (all[0] == INT_MAX)
      return;
    else
    {
      R = all[0];
      interactive = all[1] == 0;
    }
  }
  I.FrameRanks = ranks;
  if (!ranks && I.Blocks.empty())
    return;
  int passes = R;
  if (interactive)
    passes = this->InteractiveRepeatLevel > 0 ? this->InteractiveRepeatLevel : R / 16;
  else if (this->RepeatLevel > 0)
    passes = this->RepeatLevel;
  passes = std::max(1, std::min(passes, R));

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

  const bool composite = ranks && this->CompositePasses;
  if (!selector)
    this->ChosenRenderPath = this->ChoosePath();
  const int path = selector ? OPENGL : composite ? CPU : this->ChosenRenderPath;
  const bool uploading = path == OPENGL &&
    std::any_of(I.Blocks.begin(), I.Blocks.end(), [](const auto& b) { return !b->Uploaded; });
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
  if (ranks && path == OPENGL)
    this->KeepShownPixelsGL(win, f);
  this->Resolve(win, f, passes);
  glFinish();
  timer->StopTimer();
  this->LastRenderPath = path;
  this->LastPassCount = passes;
  this->LastRenderSeconds = timer->GetElapsedTime();
  this->TimeToDraw = this->LastRenderSeconds;
}

bool vtkPBVRParticleMapper::ReadSceneDepth(vtkOpenGLRenderWindow* win, const Frame& f)
{
  Internals& I = *this->Impl;
  const size_t pixels = static_cast<size_t>(f.Width) * f.Height;
  vtkOpenGLState* ostate = win->GetState();
  unsigned int frameFBO = 0, frameDrawBuffer = 0;
  ostate->GetCurrentDrawFramebufferState(frameFBO, frameDrawBuffer);
  I.HostDepth.resize(pixels);
  ostate->PushFramebufferBindings();
  while (glGetError() != GL_NO_ERROR)
  {
  }
  ostate->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, frameFBO);
  ostate->vtkglPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(f.X0, f.Y0, f.Width, f.Height, GL_DEPTH_COMPONENT, GL_FLOAT, I.HostDepth.data());
  const bool haveDepth = glGetError() == GL_NO_ERROR;
  ostate->PopFramebufferBindings();
  if (!haveDepth)
  {
    vtkWarningMacro("Could not read the scene's depth: particles are not occluded by it.");
    std::fill(I.HostDepth.begin(), I.HostDepth.end(), 1.0f);
  }
  /* Several ranks: the nearest scene of all, and the pixels this one shows. */
  if (I.FrameRanks && !I.FrameRanks->ShareScene(I.HostDepth.data(), pixels))
    return false;
  return haveDepth;
}

/* The sums into the textures the resolve reads. */
void vtkPBVRParticleMapper::UploadSums(vtkOpenGLRenderWindow* win, int w, int h)
{
  Internals& I = *this->Impl;
  vtkPBVRGL::Size(I.Sum, win, w, h, false);
  vtkPBVRGL::Size(I.DepthSum, win, w, h, false);
  win->GetState()->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  I.Sum->Activate();
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, I.HostSum.data());
  I.Sum->Deactivate();
  I.DepthSum->Activate();
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_FLOAT, I.HostDepthSum.data());
  I.DepthSum->Deactivate();
}

void vtkPBVRParticleMapper::KeepShownPixelsGL(vtkOpenGLRenderWindow* win, const Frame& f)
{
  /* The GPU's sums, read back, zeroed where another rank shows the pixel,
   * and uploaded again (a few milliseconds a frame, under MPI only). */
  Internals& I = *this->Impl;
  const size_t pixels = static_cast<size_t>(f.Width) * f.Height;
  this->ReadSceneDepth(win, f);
  I.HostSum.resize(4 * pixels);
  I.HostDepthSum.resize(pixels);
  win->GetState()->vtkglPixelStorei(GL_PACK_ALIGNMENT, 4);
  I.Sum->Activate();
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, I.HostSum.data());
  I.Sum->Deactivate();
  I.DepthSum->Activate();
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RED, GL_FLOAT, I.HostDepthSum.data());
  I.DepthSum->Deactivate();
  I.FrameRanks->KeepShown(I.HostSum.data(), I.HostDepthSum.data());
  this->UploadSums(win, f.Width, f.Height);
}

bool vtkPBVRParticleMapper::DrawPassesCPU(vtkOpenGLRenderWindow* win, const Frame& f, int passes)
{
  Internals& I = *this->Impl;
  const int w = f.Width, h = f.Height;
  const size_t pixels = static_cast<size_t>(w) * h;

  /* The scene's depth, read back once. */
  const bool haveDepth = this->ReadSceneDepth(win, f);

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
    for (const vtkPBVRParticleBlock::Level& level : b->Levels) /* one splat block a side */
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
  I.HostSum.resize(4 * pixels);
  I.HostDepthSum.resize(pixels);
  int64_t drawn = 0;
  vtkPBVRPassCompositor* ranks = I.FrameRanks;
  this->LastCompositeBytes = 0;
  this->MostHeldParticles = this->TotalHeldParticles = this->GetHeldParticleCount();
  if (ranks && this->CompositePasses)
  {
    const int rc = ranks->Composite(I.Splat.get(), view, blocks.data(), static_cast<int>(blocks.size()),
      passes, this->NumberOfThreads, this->GetHeldParticleCount(), I.HostSum.data(),
      I.HostDepthSum.data(), &drawn);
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
    if (pbvr_splat(I.Splat.get(), &view, blocks.data(), static_cast<int>(blocks.size()), passes,
          this->NumberOfThreads, I.HostSum.data(), I.HostDepthSum.data(), &drawn) != 0)
    {
      vtkErrorMacro("Out of memory for the CPU's pass images (" << w << " x " << h << ").");
      return false;
    }
    if (ranks)
      ranks->KeepShown(I.HostSum.data(), I.HostDepthSum.data());
  }
  this->LastParticleCount = drawn;
  this->UploadSums(win, w, h);
  return true;
}

void vtkPBVRParticleMapper::Resolve(vtkOpenGLRenderWindow* win, const Frame& f, int passes)
{
  Internals& I = *this->Impl;
  vtkOpenGLState* ostate = win->GetState();
  vtkPBVRGL::SavedState saved(ostate);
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

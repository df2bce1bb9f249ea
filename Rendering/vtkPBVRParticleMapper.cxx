// vtkPBVRParticleMapper: its settings, its input, a frame's steps (Render),
// the choice of path and the lookup table. The CPU path's adapter to
// pbvr_splat: vtkPBVRParticleMapperCPU.cxx; the OpenGL passes and
// selection: vtkPBVRParticleMapperGL.cxx; the scene's depth, the sums and
// their mean blended into the frame: vtkPBVRParticleMapperFrame.cxx.
#include "vtkPBVRLeaves.h"
#include "vtkPBVRParticleMapperInternals.h"

#include "vtkAlgorithmOutput.h"
#include "vtkDataArray.h"
#include "vtkHardwareSelector.h"
#include "vtkInformation.h"
#include "vtkLogger.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLCamera.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRenderer.h"
#include "vtkTimerLog.h"
#include "vtkVolume.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>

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

/* The mapper's input, brought up to date: the one place it is read. */
vtkDataObject* UpdatedInput(vtkAlgorithm* mapper)
{
  if (mapper->GetNumberOfInputConnections(0) < 1)
    return nullptr;
  mapper->GetInputAlgorithm(0, 0)->Update(mapper->GetInputConnection(0, 0)->GetIndex());
  return mapper->GetInputDataObject(0, 0);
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
  if (several == (this->Impl->Ranks.Compositor != nullptr))
    return;
  this->Impl->Ranks.Compositor.reset(several ? new vtkPBVRPassCompositor(c) : nullptr);
  this->Modified();
}

vtkIdType vtkPBVRParticleMapper::GetHeldParticleCount() const
{
  return this->Impl->Input.Count();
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
  for (vtkPolyData* leaf : vtkPBVRLeaves<vtkPolyData>(particles))
  {
    if (leaf->GetNumberOfPoints() == 0 || !leaf->GetPoints())
      continue;
    /* From the points' value ranges: the filter hands them over with the
     * array, so this costs nothing (the data set's own bounds are a scan of
     * every point, 0.3 s per 10 million). */
    double b[6];
    vtkDataArray* xyz = leaf->GetPoints()->GetData();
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
  Internals::LookupTable& T = this->Impl->Lut;
  vtkScalarsToColors* lut = this->LookupTable;
  if (!lut)
    return false;
  if (!T.Sampled.Bytes.empty() && T.Source == lut && T.Time >= lut->GetMTime())
    return true;
  /* Entry k is the colour at the middle of the k-th of Size equal steps of
   * the range (in log10 when the table is logarithmic). */
  T.Sampled = vtkPBVRColorTable::Sample(
    lut, vtkPBVRColorTable::Size, vtkPBVRColorTable::Middles, true, 4);
  T.Source = lut;
  T.Time = lut->GetMTime();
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

/* A frame: the input's blocks, the passes, the view, the path; then the
 * passes drawn (or the selection), their mean blended into the frame. */
void vtkPBVRParticleMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  auto win = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!win)
  {
    vtkErrorMacro("vtkPBVRParticleMapper needs an OpenGL render window.");
    return;
  }
  vtkDataObject* input = UpdatedInput(this);
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  bool changed = false;
  if (!this->ReadInput(input, &changed))
    return;
  this->LastPassCount = 0;
  this->LastParticleCount = 0;

  vtkHardwareSelector* selector = ren->GetSelector();
  Frame f;
  ren->GetTiledSizeAndOrigin(&f.Width, &f.Height, &f.X0, &f.Y0);
  int passes = 0;
  if (!this->ChoosePasses(win, selector != nullptr, f, &passes))
    return;
  this->SetUpView(ren, vol, f);
  const int path = this->PathOfFrame(selector != nullptr);
  bool uploaded = false;
  if (!this->UploadForPath(path, &uploaded))
    return;
  if (changed || uploaded)
  {
    timer->StopTimer();
    this->LastUploadSeconds = timer->GetElapsedTime();
  }

  if (selector)
  {
    this->Select(ren, win, f, passes);
    return;
  }
  if (this->RefinesFrame(input, path, passes))
  {
    if (!this->DrawRefined(win, f, input, path, &passes))
      return;
  }
  else
  {
    this->Impl->Refine.Key.clear(); /* the next still frame starts anew */
    this->Impl->Refine.Refining = false;
    this->LastNoise = -1.0;
    if (!this->DrawPasses(win, f, passes, path))
      return;
  }
  this->Resolve(win, f, passes);
  glFinish();
  timer->StopTimer();
  this->LastRenderPath = path;
  this->LastPassCount = passes;
  this->LastRenderSeconds = timer->GetElapsedTime();
  this->TimeToDraw = this->LastRenderSeconds;
}

/* The blocks, read again when the input changed (*changed); false when
 * they could not be read. */
bool vtkPBVRParticleMapper::ReadInput(vtkDataObject* input, bool* changed)
{
  const std::string scalarsName = this->ColorArrayName ? this->ColorArrayName : "";
  this->LastUploadSeconds = 0.0;
  return this->Impl->Input.Update(input, scalarsName, this->LookupTable != nullptr, this, changed);
}

/* The passes of this frame: R (the fewest of the blocks, or of all ranks),
 * capped by RepeatLevel, or InteractiveRepeatLevel while the camera moves;
 * false when there is nothing to draw. */
bool vtkPBVRParticleMapper::ChoosePasses(
  vtkOpenGLRenderWindow* win, bool selecting, const Frame& f, int* passes)
{
  Internals& I = *this->Impl;
  int R = I.Input.RepeatLevel();
  bool interactive = !selecting && win->GetDesiredUpdateRate() >= 1.0;
  I.Ranks.Frame = selecting ? nullptr : I.Ranks.Compositor.get();
  if (I.Ranks.Frame && !this->AgreeWithRanks(f, &R, &interactive))
    return false;
  if (!I.Ranks.Frame && I.Input.Blocks.empty())
    return false;
  I.Interactive = interactive;
  int n = R;
  if (interactive)
    n = this->InteractiveRepeatLevel > 0 ? this->InteractiveRepeatLevel : R / 16;
  else if (this->RepeatLevel > 0)
    n = this->RepeatLevel;
  *passes = std::max(1, std::min(n, R));
  return f.Width >= 1 && f.Height >= 1;
}

/* Several ranks: every rank draws the frame, with the same passes, even one
 * without particles (a selection is drawn by each alone), on images of the
 * same size (a tile display's ranks draw their own tiles: each then draws
 * alone, and the frame's ranks become none). False when no rank has
 * particles. */
bool vtkPBVRParticleMapper::AgreeWithRanks(const Frame& f, int* R, bool* interactive)
{
  Internals& I = *this->Impl;
  int mine[4] = { I.Input.Blocks.empty() ? INT_MAX : *R, *interactive ? 0 : 1, f.Width * f.Height,
    -f.Width * f.Height },
      all[4];
  I.Ranks.Frame->GetController()->AllReduce(mine, all, 4, vtkCommunicator::MIN_OP);
  if (all[2] != -all[3])
  {
    if (!I.Ranks.WarnedTiles)
      vtkWarningMacro("The ranks draw images of different sizes (a tile display): each draws "
                      "its own particles alone, without compositing or the rank that shows "
                      "each pixel.");
    I.Ranks.WarnedTiles = true;
    I.Ranks.Frame = nullptr;
    return true;
  }
  if (all[0] == INT_MAX)
    return false;
  *R = all[0];
  *interactive = all[1] == 0;
  return true;
}

/* The matrices: model (the volume's matrix) to world to view to clip; the
 * pixels of a unit side at w = 1; the largest point size. */
void vtkPBVRParticleMapper::SetUpView(vtkRenderer* ren, vtkVolume* vol, Frame& f)
{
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
  Internals& I = *this->Impl;
  if (I.MaxPointSize <= 0.f)
  {
    float range[2] = { 1.f, 1.f };
    glGetFloatv(GL_ALIASED_POINT_SIZE_RANGE, range);
    I.MaxPointSize = range[1];
  }
}

/* The path that draws this frame: OpenGL for a selection, the CPU when the
 * ranks composite their passes, otherwise RenderPath's choice. */
int vtkPBVRParticleMapper::PathOfFrame(bool selecting)
{
  const bool composite = this->Impl->Ranks.Frame && this->CompositePasses;
  if (!selecting)
    this->ChosenRenderPath = this->ChoosePath();
  return selecting ? OPENGL : composite ? CPU : this->ChosenRenderPath;
}

/* The blocks' GL buffers where the OpenGL path draws them (*uploaded:
 * something was); false, with no blocks, when an upload failed. */
bool vtkPBVRParticleMapper::UploadForPath(int path, bool* uploaded)
{
  Internals& I = *this->Impl;
  *uploaded = path == OPENGL && !I.Input.Uploaded();
  vtkIdType failed = 0;
  if (*uploaded && !I.Input.UploadGL(&failed))
  {
    vtkErrorMacro("Could not upload " << failed << " particles to the GPU.");
    I.Input.Release();
    return false;
  }
  return true;
}

/* The passes into the sums, by the path; under several ranks on the OpenGL
 * path, the sums kept only where this rank shows the pixel. */
bool vtkPBVRParticleMapper::DrawPasses(
  vtkOpenGLRenderWindow* win, const Frame& f, int passes, int path)
{
  if (!(path == CPU ? this->DrawPassesCPU(win, f, passes) : this->DrawPassesGL(win, f, passes)))
    return false;
  if (this->Impl->Ranks.Frame && path == OPENGL)
  {
    this->SceneDepthOnHost(win, f); /* which pixels this rank shows */
    this->KeepShownPixelsGL(win, f);
  }
  return true;
}

void vtkPBVRParticleMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const double* b = this->ParticleBounds;
  os << indent << "RepeatLevel: " << this->RepeatLevel << "\n"
     << indent << "InteractiveRepeatLevel: " << this->InteractiveRepeatLevel << "\n"
     << indent << "Shading: " << this->Shading << "\n"
     << indent << "Ambient: " << this->Ambient << "\n"
     << indent << "Diffuse: " << this->Diffuse << "\n"
     << indent << "Seed: " << this->Seed << "\n"
     << indent << "RenderPath: " << this->RenderPath << "\n"
     << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n"
     << indent << "LookupTable: " << this->LookupTable << "\n"
     << indent << "ColorArrayName: " << (this->ColorArrayName ? this->ColorArrayName : "(none)")
     << "\n"
     << indent << "Controller: "
     << (this->Impl->Ranks.Compositor ? "several processes" : "(none: this process alone)") << "\n"
     << indent << "CompositePasses: " << this->CompositePasses << "\n"
     << indent << "RefineByRegion: " << this->RefineByRegion << "\n"
     << indent << "ParticleBounds: (" << b[0] << ", " << b[1] << ", " << b[2] << ", " << b[3]
     << ", " << b[4] << ", " << b[5] << ")\n"
     << indent << "ChosenRenderPath: " << this->ChosenRenderPath << "\n"
     << indent << "LastRenderPath: " << this->GetLastRenderPathName() << "\n"
     << indent << "LastPassCount: " << this->LastPassCount << "\n"
     << indent << "LastParticleCount: " << this->LastParticleCount << "\n"
     << indent << "LastRenderSeconds: " << this->LastRenderSeconds << "\n"
     << indent << "LastUploadSeconds: " << this->LastUploadSeconds << "\n"
     << indent << "LastCompositeBytes: " << this->LastCompositeBytes << "\n"
     << indent << "MostHeldParticles: " << this->MostHeldParticles << "\n"
     << indent << "TotalHeldParticles: " << this->TotalHeldParticles << "\n"
     << indent << "HeldParticleCount: " << this->GetHeldParticleCount() << "\n";
}

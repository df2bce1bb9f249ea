#include "vtkPBVRParticleMapper.h"
#include "vtkPBVRParticleShaders.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkHardwareSelector.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLError.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkRenderer.h"
#include "vtkScalarsToColors.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkPBVRParticleMapper);

namespace
{
/* One vtkPolyData of particles and its buffers on the GPU. */
struct Block
{
  vtkPolyData* Data = nullptr; // not owned; identifies the block
  vtkMTimeType UploadTime = 0;
  unsigned int FlatIndex = 0;
  double Side = 0.0;               // l, object space
  std::vector<vtkIdType> Offsets; // R + 1
  bool HasNormals = false;
  bool HasScalars = false;   // the colour array's values, mapped through the lookup table
  std::string ScalarsName;   // the colour array they came from
  vtkNew<vtkOpenGLBufferObject> Points, Colors, Normals, Scalars;
  vtkNew<vtkOpenGLVertexArrayObject> VAO;
};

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
}

struct vtkPBVRParticleMapper::Internals
{
  std::vector<std::unique_ptr<Block>> Blocks;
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
  // The lookup table sampled over its range (LutSize RGBA texels), rebuilt
  // when the table changes: a colour edit costs one frame, no upload.
  static constexpr int LutSize = 4096;
  vtkSmartPointer<vtkTextureObject> Lut;
  vtkMTimeType LutTime = 0;
  vtkScalarsToColors* LutTable = nullptr;
  double LutRange[2] = { 0.0, 1.0 };
  bool LutLog = false;

  /* The particles' buffers (the input changed). */
  void ReleaseBlocks()
  {
    for (auto& b : this->Blocks)
    {
      b->Points->ReleaseGraphicsResources();
      b->Colors->ReleaseGraphicsResources();
      b->Normals->ReleaseGraphicsResources();
      b->Scalars->ReleaseGraphicsResources();
      b->VAO->ReleaseGraphicsResources();
    }
    this->Blocks.clear();
    this->BlocksTime = 0;
    this->BlocksInput = nullptr;
  }

  /* Everything on the GPU (the window goes). */
  void Release(vtkWindow* win)
  {
    this->ReleaseBlocks();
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
    if (this->Accumulate)
      this->Accumulate->ReleaseGraphicsResources(win);
    if (this->Resolve)
      this->Resolve->ReleaseGraphicsResources(win);
    if (this->Depth)
      this->Depth->ReleaseGraphicsResources(win);
    this->Depth.reset();
    this->Accumulate.reset();
    this->LutTime = 0;
    this->Resolve.reset();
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

/* Pass offsets from the field data; without them, one pass of all points. */
std::vector<vtkIdType> PassOffsets(vtkPolyData* pd)
{
  std::vector<vtkIdType> offsets;
  auto a = vtkIdTypeArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("PBVRPassOffsets"));
  vtkIdType n = pd->GetNumberOfPoints();
  if (a && a->GetNumberOfTuples() >= 2 && a->GetValue(a->GetNumberOfTuples() - 1) == n)
    offsets.assign(a->GetPointer(0), a->GetPointer(0) + a->GetNumberOfTuples());
  else
    offsets = { 0, n };
  return offsets;
}
}

static vtkDataObject* UpdatedInput(vtkAlgorithm* mapper)
{
  if (mapper->GetNumberOfInputConnections(0) < 1)
    return nullptr;
  mapper->GetInputAlgorithm(0, 0)->Update(mapper->GetInputConnection(0, 0)->GetIndex());
  return mapper->GetInputDataObject(0, 0);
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

namespace
{
/* The order that sorts the particles by pass, when they are not (ParaView
 * appended several ranks' outputs) but carry their pass ("PBVRPass"): a
 * counting sort; offsets become the sorted pass offsets. Empty: in order. */
std::vector<vtkIdType> PassOrder(vtkPolyData* pd, std::vector<vtkIdType>& offsets)
{
  auto pass = vtkUnsignedShortArray::SafeDownCast(pd->GetPointData()->GetArray("PBVRPass"));
  vtkIdType n = pd->GetNumberOfPoints();
  if (!pass || pass->GetNumberOfTuples() != n)
    return {};
  auto repeat = vtkDataArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("PBVRRepeatLevel"));
  int R = repeat && repeat->GetNumberOfTuples() > 0 ? static_cast<int>(repeat->GetTuple1(0)) : 0;
  const unsigned short* p = pass->GetPointer(0);
  for (vtkIdType i = 0; i < n; i++)
    R = std::max(R, p[i] + 1);
  offsets.assign(R + 1, 0);
  for (vtkIdType i = 0; i < n; i++)
    offsets[p[i] + 1]++;
  for (int r = 0; r < R; r++)
    offsets[r + 1] += offsets[r];
  std::vector<vtkIdType> cursor(offsets.begin(), offsets.end() - 1), order(n);
  for (vtkIdType i = 0; i < n; i++)
    order[cursor[p[i]]++] = i;
  return order;
}

/* Uploads nc components of n tuples of `a` as float32, in `order` when it is
 * not empty: a float array in its own order goes up from its own memory
 * (no copy: 3.2 s for 18 M particles with copies through GetComponent). */
bool UploadFloats(vtkOpenGLBufferObject* buffer, vtkDataArray* a, int nc, vtkIdType n,
  const std::vector<vtkIdType>& order)
{
  if (a->GetDataType() == VTK_FLOAT && a->GetNumberOfComponents() == nc && order.empty())
    return buffer->Upload(static_cast<const float*>(a->GetVoidPointer(0)),
      static_cast<size_t>(nc) * n, vtkOpenGLBufferObject::ArrayBuffer);
  std::vector<float> v(static_cast<size_t>(nc) * n);
  if (a->GetDataType() == VTK_FLOAT && a->GetNumberOfComponents() == nc)
  {
    const float* src = static_cast<const float*>(a->GetVoidPointer(0));
    for (vtkIdType i = 0; i < n; i++)
      std::copy_n(src + nc * order[i], nc, v.data() + nc * i);
  }
  else
    for (vtkIdType i = 0; i < n; i++)
      for (int c = 0; c < nc; c++)
        v[nc * i + c] = static_cast<float>(a->GetComponent(order.empty() ? i : order[i], c));
  return buffer->Upload(v, vtkOpenGLBufferObject::ArrayBuffer);
}

/* The array whose values the lookup table colours: the named point array,
 * or the active scalars when no name is given; single-component only. */
vtkDataArray* ColorScalars(vtkPolyData* pd, const std::string& name)
{
  vtkDataArray* a = name.empty() ? pd->GetPointData()->GetScalars()
                                 : pd->GetPointData()->GetArray(name.c_str());
  return a && a->GetNumberOfComponents() == 1 ? a : nullptr;
}

/* Uploads one block's points, colours (RGBA8, or the scalars when there is
 * a lookup table) and normals, in pass order. */
bool Upload(Block& b, vtkPolyData* pd, const std::string& scalarsName, bool mapScalars,
  bool& warnedNoColors, vtkObject* self)
{
  vtkIdType n = pd->GetNumberOfPoints();
  b.Offsets = PassOffsets(pd);
  std::vector<vtkIdType> order;
  if (b.Offsets.size() == 2)
    order = PassOrder(pd, b.Offsets);
  auto at = [&](vtkIdType i) { return order.empty() ? i : order[i]; };
  if (!UploadFloats(b.Points, pd->GetPoints()->GetData(), 3, n, order))
    return false;

  vtkDataArray* scalars = mapScalars ? ColorScalars(pd, scalarsName) : nullptr;
  b.HasScalars = scalars != nullptr;
  b.ScalarsName = scalarsName;
  if (b.HasScalars)
  {
    if (!UploadFloats(b.Scalars, scalars, 1, n, order))
      return false;
  }
  if (!b.HasScalars) /* else the colour comes from the lookup table */
  {
    std::vector<unsigned char> rgba(4 * n, 255);
    auto colors = vtkUnsignedCharArray::SafeDownCast(pd->GetPointData()->GetArray("Colors"));
    if (colors && colors->GetNumberOfComponents() >= 3)
    {
      int nc = colors->GetNumberOfComponents();
      const unsigned char* c = colors->GetPointer(0);
      for (vtkIdType i = 0; i < n; i++)
        for (int k = 0; k < 3; k++)
          rgba[4 * i + k] = c[nc * at(i) + k];
    }
    else if (!warnedNoColors)
    {
      warnedNoColors = true;
      vtkWarningWithObjectMacro(self,
        "Particles without a uint8 \"Colors\" array or a scalar array with a lookup table: drawn white.");
    }
    if (!b.Colors->Upload(rgba, vtkOpenGLBufferObject::ArrayBuffer))
      return false;
  }

  vtkDataArray* normals = pd->GetPointData()->GetArray("Normals");
  b.HasNormals = normals && normals->GetNumberOfComponents() == 3;
  if (b.HasNormals)
  {
    if (!UploadFloats(b.Normals, normals, 3, n, order))
      return false;
  }
  vtkDataArray* side = vtkDataArray::SafeDownCast(
    pd->GetFieldData()->GetAbstractArray("PBVRParticleSide"));
  b.Side = side && side->GetNumberOfTuples() > 0 ? side->GetTuple1(0) : 0.0;
  b.UploadTime = pd->GetMTime();
  return true;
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
}

bool vtkPBVRParticleMapper::UpdateLookupTexture(vtkOpenGLRenderWindow* win)
{
  Internals& I = *this->Impl;
  vtkScalarsToColors* lut = this->LookupTable;
  if (!lut)
    return false;
  if (I.Lut && I.Lut->GetHandle() && I.LutTable == lut && I.LutTime >= lut->GetMTime())
    return true;
  const double* range = lut->GetRange();
  I.LutLog = lut->UsingLogScale() && range[0] > 0.0 && range[1] > 0.0;
  I.LutRange[0] = range[0];
  I.LutRange[1] = range[1];
  /* Texel k is the colour at the middle of the k-th of LutSize equal steps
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
  if (!I.Lut)
  {
    I.Lut = NewTexture(win);
    I.Lut->SetMinificationFilter(vtkTextureObject::Linear);
    I.Lut->SetMagnificationFilter(vtkTextureObject::Linear);
  }
  I.Lut->ReleaseGraphicsResources(win);
  if (!I.Lut->Create2DFromRaw(Internals::LutSize, 1, 4, VTK_UNSIGNED_CHAR, rgba->GetVoidPointer(0)))
  {
    vtkErrorMacro("Could not upload the lookup table as a texture.");
    return false;
  }
  I.LutTable = lut;
  I.LutTime = lut->GetMTime();
  return true;
}

void vtkPBVRParticleMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  this->Impl->Release(win);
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

  /* Blocks: re-upload when the input changed. */
  auto leaves = Leaves(input);
  bool same = input == I.BlocksInput && input && input->GetMTime() <= I.BlocksTime &&
    leaves.size() == I.Blocks.size();
  const std::string scalarsName = this->ColorArrayName ? this->ColorArrayName : "";
  const bool mapScalars = this->LookupTable != nullptr;
  for (size_t i = 0; same && i < leaves.size(); i++)
    same = I.Blocks[i]->Data == leaves[i].first &&
      leaves[i].first->GetMTime() <= I.Blocks[i]->UploadTime &&
      I.Blocks[i]->ScalarsName == scalarsName &&
      I.Blocks[i]->HasScalars == (mapScalars && ColorScalars(leaves[i].first, scalarsName));
  this->LastUploadSeconds = 0.0;
  if (!same)
  {
    I.ReleaseBlocks();
    for (auto& leaf : leaves)
    {
      if (leaf.first->GetNumberOfPoints() == 0)
        continue;
      auto b = std::make_unique<Block>();
      b->Data = leaf.first;
      b->FlatIndex = leaf.second;
      if (!Upload(*b, leaf.first, scalarsName, mapScalars, I.WarnedNoColors, this))
      {
        vtkErrorMacro("Could not upload " << leaf.first->GetNumberOfPoints()
                                          << " particles to the GPU.");
        I.ReleaseBlocks();
        return;
      }
      if (b->Side <= 0.0)
      {
        vtkErrorMacro("Particles without PBVRParticleSide field data: not made by the PBVR "
                      "Layered Sampling filter?");
        I.ReleaseBlocks();
        return;
      }
      I.Blocks.push_back(std::move(b));
    }
    I.BlocksInput = input;
    I.BlocksTime = input ? input->GetMTime() : 0;
    timer->StopTimer();
    this->LastUploadSeconds = timer->GetElapsedTime();
  }
  this->LastPassCount = 0;
  this->LastParticleCount = 0;
  if (I.Blocks.empty())
    return;

  /* Passes to draw. */
  int R = 0;
  for (auto& b : I.Blocks)
  {
    int r = static_cast<int>(b->Offsets.size()) - 1;
    R = R == 0 ? r : std::min(R, r);
  }
  vtkHardwareSelector* selector = ren->GetSelector();
  bool interactive = !selector && win->GetDesiredUpdateRate() >= 1.0;
  int passes = R;
  if (interactive)
    passes = this->InteractiveRepeatLevel > 0 ? this->InteractiveRepeatLevel : R / 16;
  else if (this->RepeatLevel > 0)
    passes = this->RepeatLevel;
  passes = std::max(1, std::min(passes, R));

  vtkOpenGLState* ostate = win->GetState();
  int w, h, x0, y0;
  ren->GetTiledSizeAndOrigin(&w, &h, &x0, &y0);
  if (w < 1 || h < 1)
    return;

  /* Matrices: model (the volume's matrix) to world to view to clip. */
  auto cam = vtkOpenGLCamera::SafeDownCast(ren->GetActiveCamera());
  vtkMatrix4x4 *wcvc, *vcdc, *wcdc;
  vtkMatrix3x3* wcvcNormals;
  cam->GetKeyMatrices(ren, wcvc, wcvcNormals, vcdc, wcdc);
  vtkNew<vtkMatrix4x4> mcwc, mcdc, mcvc;
  vtkMatrix4x4::Transpose(vol->GetMatrix(), mcwc); // VTK's key matrices are transposed
  vtkMatrix4x4::Multiply4x4(mcwc, wcdc, mcdc);
  vtkMatrix4x4::Multiply4x4(mcwc, wcvc, mcvc);
  vtkNew<vtkMatrix3x3> m3, normals;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      m3->SetElement(i, j, vol->GetMatrix()->GetElement(i, j));
  double modelScale = std::cbrt(std::fabs(m3->Determinant()));
  m3->Invert();
  vtkMatrix3x3::Multiply3x3(m3, wcvcNormals, normals);

  /* The particle program. */
  if (I.MaxPointSize <= 0.f)
  {
    float range[2] = { 1.f, 1.f };
    glGetFloatv(GL_ALIASED_POINT_SIZE_RANGE, range);
    I.MaxPointSize = range[1];
  }
  vtkShaderProgram* prog =
    win->GetShaderCache()->ReadyShaderProgram(vtkPBVRParticleVS, vtkPBVRParticleFS, "");
  if (!prog)
  {
    vtkErrorMacro("The particle shader did not compile.");
    return;
  }
  prog->SetUniformMatrix("MCDCMatrix", mcdc);
  prog->SetUniformMatrix("MCVCMatrix", mcvc);
  prog->SetUniformMatrix("normalMatrix", normals);
  prog->SetUniformi("seed", this->Seed);
  prog->SetUniformi("parallelProjection", cam->GetParallelProjection() ? 1 : 0);
  prog->SetUniformf("ambient", static_cast<float>(this->Ambient));
  prog->SetUniformf("diffuse", static_cast<float>(this->Diffuse));
  prog->SetUniformf("maxPointSize", I.MaxPointSize);
  double pixelsAtUnitW = vcdc->GetElement(1, 1) * 0.5 * h * modelScale;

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
  struct TextureGuard /* frees the texture unit on every way out */
  {
    vtkTextureObject* Texture;
    ~TextureGuard()
    {
      if (this->Texture)
        this->Texture->Deactivate();
    }
  } lutGuard{ useLut ? I.Lut.Get() : nullptr };
  auto bindBlock = [&](Block& b) {
    b.VAO->Bind();
    b.VAO->AddAttributeArray(prog, b.Points, "vertexMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
    /* A block uploaded for the lookup table has no colours; without the
     * table's texture (an error said why) it is drawn in colorIn's default. */
    const bool lutBlock = useLut && b.HasScalars;
    if (lutBlock)
      b.VAO->AddAttributeArray(prog, b.Scalars, "scalarIn", 0, sizeof(float), VTK_FLOAT, 1, false);
    else if (!b.HasScalars)
      b.VAO->AddAttributeArray(prog, b.Colors, "colorIn", 0, 4, VTK_UNSIGNED_CHAR, 4, true);
    prog->SetUniformi("useLut", lutBlock ? 1 : 0);
    if (b.HasNormals)
      b.VAO->AddAttributeArray(
        prog, b.Normals, "normalMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
    prog->SetUniformf("sidePixelsAtUnitW", static_cast<float>(b.Side * pixelsAtUnitW));
    prog->SetUniformi("shading", this->Shading && b.HasNormals ? 1 : 0);
  };

  vtkOpenGLState::ScopedglEnableDisable depthSaver(ostate, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blendSaver(ostate, GL_BLEND);
  vtkOpenGLState::ScopedglDepthMask maskSaver(ostate);
  vtkOpenGLState::ScopedglDepthFunc funcSaver(ostate);
  vtkOpenGLState::ScopedglViewport viewportSaver(ostate);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFuncSaver(ostate);
  vtkOpenGLState::ScopedglClearColor clearSaver(ostate);
  glEnable(GL_PROGRAM_POINT_SIZE);

  if (selector)
  {
    /* Selection: every particle of the passes, opaque, into the selector's
     * frame, depth-tested and depth-writing like opaque geometry. */
    int pass = selector->GetCurrentPass();
    int mode = 1;
    if (pass == vtkHardwareSelector::POINT_ID_LOW24 || pass == vtkHardwareSelector::CELL_ID_LOW24)
      mode = 2;
    else if (pass == vtkHardwareSelector::POINT_ID_HIGH24 ||
      pass == vtkHardwareSelector::CELL_ID_HIGH24)
      mode = 3;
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
      selector->UpdateMaximumPointId(b->Offsets[passes]);
      selector->UpdateMaximumCellId(b->Offsets[passes]);
      selector->RenderCompositeIndex(b->FlatIndex);
      prog->SetUniform3f("selectionColor", selector->GetPropColorValue());
      bindBlock(*b);
      glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(b->Offsets[passes]));
      b->VAO->Release();
      this->LastParticleCount += b->Offsets[passes];
    }
    selector->EndRenderProp();
    glDisable(GL_PROGRAM_POINT_SIZE);
    this->LastPassCount = passes;
    return;
  }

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
  if (!I.Resolve)
    I.Resolve.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkPBVRResolveFS, ""));
  if (!I.Depth)
    I.Depth.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkPBVRDepthFS, ""));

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
    depthOrigin[0] = x0;
    depthOrigin[1] = y0;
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
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, x0, y0, w, h);
    I.SceneDepth->Deactivate();
    if (glGetError() == GL_NO_ERROR)
      sceneDepth = I.SceneDepth;
    else
      vtkWarningMacro("Could not read the scene's depth: particles are not occluded by it.");
  }

  /* The passes. */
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
      bindBlock(*b);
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

  /* The mean over the scene, into the frame. */
  ostate->vtkglViewport(x0, y0, w, h);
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

  glFinish();
  timer->StopTimer();
  this->LastPassCount = passes;
  this->LastRenderSeconds = timer->GetElapsedTime();
  this->TimeToDraw = this->LastRenderSeconds;
}

void vtkPBVRParticleMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RepeatLevel: " << this->RepeatLevel << "\n"
     << indent << "InteractiveRepeatLevel: " << this->InteractiveRepeatLevel << "\n"
     << indent << "Shading: " << this->Shading << "\n"
     << indent << "Ambient: " << this->Ambient << "\n"
     << indent << "Diffuse: " << this->Diffuse << "\n"
     << indent << "Seed: " << this->Seed << "\n";
}

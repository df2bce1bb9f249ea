// pbvr_scene: see pbvr_scene.h.
#include "pbvr_scene.h"

#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkProjectedTetrahedraMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGridPartialPreIntegration.h>
#include <vtkUnstructuredGridVolumeRayCastMapper.h>
#include <vtkUnstructuredGridVolumeZSweepMapper.h>
#include <vtkVolumeProperty.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

namespace pbvr_scene
{
namespace
{
bool fail(std::string* why, const std::string& msg)
{
  if (why)
    *why = msg;
  return false;
}

// First single-component floating-point point array with a non-empty range.
vtkDataArray* pick_array(vtkPointData* pd)
{
  for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
  {
    vtkDataArray* a = pd->GetArray(i);
    if (!a || !a->GetName() || a->GetNumberOfComponents() != 1 ||
      (a->GetDataType() != VTK_FLOAT && a->GetDataType() != VTK_DOUBLE))
      continue;
    double r[2];
    a->GetRange(r, 0);
    if (r[1] > r[0])
      return a;
  }
  return nullptr;
}

// VTK 9.2's vtkUnstructuredGridPartialPreIntegration (used by the ray caster
// and ZSweep, directly or to fill the vtkUnstructuredGridPreIntegration table)
// takes only the *first* opacity node as a control point and evaluates the
// opacity at the colour nodes, so an opacity peak between colour nodes
// vanishes.  Returns a copy of ctf with extra nodes at every opacity node
// (colour taken from ctf, so an RGB-space ctf describes the same function).
vtkSmartPointer<vtkColorTransferFunction> with_opacity_nodes(
  vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf)
{
  auto out = vtkSmartPointer<vtkColorTransferFunction>::New();
  out->DeepCopy(ctf);
  for (int i = 0; i < pwf->GetSize(); ++i)
  {
    double node[4], rgb[3];
    pwf->GetNodeValue(i, node);
    ctf->GetColor(node[0], rgb);
    out->AddRGBPoint(node[0], rgb[0], rgb[1], rgb[2]);
  }
  return out;
}

// VTK's unstructured-grid volume mappers read the opacity value as an
// attenuation per unit distance (opacity over u = 1 - exp(-value)); ParaView's
// convention, and PBVR's, is that the value is the opacity over u. Returns
// the attenuation -ln(1 - alpha) of pwf at its nodes and 512 uniform points.
vtkSmartPointer<vtkPiecewiseFunction> attenuation_of(vtkPiecewiseFunction* pwf)
{
  auto out = vtkSmartPointer<vtkPiecewiseFunction>::New();
  double r[2];
  pwf->GetRange(r);
  auto add = [&](double s) {
    double a = std::min(pwf->GetValue(s), 1.0 - std::ldexp(1.0, -20));
    out->AddPoint(s, -std::log1p(-a));
  };
  for (int i = 0; i <= 512; ++i)
    add(r[0] + (r[1] - r[0]) * i / 512.0);
  for (int i = 0; i < pwf->GetSize(); ++i)
  {
    double node[4];
    pwf->GetNodeValue(i, node);
    add(node[0]);
  }
  return out;
}
} // namespace

bool load_dataset(
  const std::string& data_dir, const std::string& name, Dataset* out, std::string* why)
{
  const char* file = name == "spx" ? "spx.vtu"
    : name == "bluntfin"           ? "bluntfin_tets.vtu"
    : name == "oxygen"             ? "oxygen_post_tets.vtu"
    : name == "combustor"          ? "combustor_tets.vtu"
                                   : nullptr;
  if (!file)
    return fail(why, "unknown dataset '" + name + "' (expected spx, bluntfin, oxygen or combustor)");
  const std::string path = (std::filesystem::path(data_dir) / file).string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return fail(why, "data file not found: " + path);

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* in = reader->GetOutput();
  if (!in || in->GetNumberOfCells() == 0)
    return fail(why, "could not read any cells from " + path);

  // Keep only tetrahedra; points and point data are shared unchanged.
  const vtkIdType ncells = in->GetNumberOfCells();
  vtkIdType ntets = 0;
  for (vtkIdType c = 0; c < ncells; ++c)
    ntets += in->GetCellType(c) == VTK_TETRA;
  if (ntets == 0)
    return fail(why, path + " contains no tetrahedra");
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (ntets == ncells)
    grid->ShallowCopy(in);
  else
  {
    grid->SetPoints(in->GetPoints());
    grid->GetPointData()->ShallowCopy(in->GetPointData());
    grid->GetCellData()->CopyAllocate(in->GetCellData(), ntets);
    grid->AllocateEstimate(ntets, 4);
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < ncells; ++c)
      if (in->GetCellType(c) == VTK_TETRA)
      {
        in->GetCellPoints(c, ids);
        grid->GetCellData()->CopyData(in->GetCellData(), c, grid->InsertNextCell(VTK_TETRA, ids));
      }
  }

  vtkDataArray* a = pick_array(grid->GetPointData());
  if (!a)
    return fail(why, path + " has no non-constant scalar point array");
  grid->GetPointData()->SetActiveScalars(a->GetName());
  out->grid = grid;
  out->name = name;
  out->array = a->GetName();
  a->GetRange(out->range, 0);
  return true;
}

namespace
{
/* f(x, y, z) at the points of n^3 cubes over [-1, 1]^3, split into tets. */
template <class F>
Dataset cube_field(int n, const char* name, F f)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(n + 1, n + 1, n + 1);
  image->SetOrigin(-1, -1, -1);
  image->SetSpacing(2.0 / n, 2.0 / n, 2.0 / n);
  vtkNew<vtkFloatArray> d;
  d->SetName(name);
  d->SetNumberOfTuples(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); i++)
  {
    double x[3];
    image->GetPoint(i, x);
    d->SetValue(i, static_cast<float>(f(x[0], x[1], x[2])));
  }
  image->GetPointData()->SetScalars(d);
  vtkNew<vtkDataSetTriangleFilter> tets;
  tets->SetInputData(image);
  tets->Update();
  Dataset data;
  data.grid = tets->GetOutput();
  data.name = name;
  data.array = name;
  d->GetRange(data.range);
  return data;
}
}

Dataset distance_field(int n)
{
  return cube_field(
    n, "distance", [](double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); });
}

Dataset marschner_lobb(int n)
{
  return cube_field(n, "MarschnerLobb", [](double x, double y, double z) {
    const double r = std::sqrt(x * x + y * y);
    return (1 - std::sin(M_PI * z / 2) + 0.25 * (1 + std::cos(2 * M_PI * 6 * std::cos(M_PI * r / 2)))) /
      2.5;
  });
}

void make_tf(const std::string& preset, const double range[2], vtkColorTransferFunction* ctf,
  vtkPiecewiseFunction* pwf)
{
  const double r0 = range[0], r1 = range[1], R = r1 - r0;
  ctf->RemoveAllPoints();
  ctf->SetColorSpaceToRGB();
  ctf->AddRGBPoint(r0, 0.230, 0.299, 0.754);
  ctf->AddRGBPoint(r0 + 0.5 * R, 0.865, 0.865, 0.865);
  ctf->AddRGBPoint(r1, 0.706, 0.016, 0.150);

  pwf->RemoveAllPoints();
  auto peak = [&](double centre, double width, double height) {
    pwf->AddPoint(r0, 0.0);
    pwf->AddPoint(centre - 0.5 * width, 0.0);
    pwf->AddPoint(centre, height);
    pwf->AddPoint(centre + 0.5 * width, 0.0);
    pwf->AddPoint(r1, 0.0);
  };
  if (preset == "sharp-peak")
    peak(r0 + 0.6 * R, 0.02 * R, 0.5);
  else if (preset == "narrow-peak")
    peak(r0 + 0.5 * R, 0.002 * R, 1.0);
  else // "smooth"
    for (int i = 0; i <= 4; ++i)
      pwf->AddPoint(r0 + 0.25 * i * R, 0.3 * 0.25 * i);
}

double default_unit_distance(vtkDataSet* ds)
{
  const vtkIdType n = ds ? ds->GetNumberOfCells() : 0;
  if (n <= 0)
    return 1.0;
  const double* b = ds->GetBounds();
  const double d = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
    (b[5] - b[4]) * (b[5] - b[4]));
  return d > 0 ? d / std::cbrt(static_cast<double>(n)) : 1.0;
}

void set_camera(vtkRenderer* ren, const double bounds[6])
{
  vtkCamera* cam = ren->GetActiveCamera();
  // Start from VTK's default orientation so repeated calls give the same view.
  cam->SetPosition(0, 0, 1);
  cam->SetFocalPoint(0, 0, 0);
  cam->SetViewUp(0, 1, 0);
  ren->ResetCamera(bounds);
  cam->Azimuth(30);
  cam->Elevation(20);
  cam->OrthogonalizeViewUp();
  ren->ResetCameraClippingRange(bounds);
}

Image grab(vtkRenderWindow* win)
{
  Image img;
  const int* sz = win->GetSize();
  if (sz[0] <= 0 || sz[1] <= 0)
    return img;
  // Back buffer: what the last Render() drew in the off-screen window.
  vtkNew<vtkUnsignedCharArray> px;
  win->GetPixelData(0, 0, sz[0] - 1, sz[1] - 1, /*front=*/0, px, /*right=*/0);
  img.w = sz[0];
  img.h = sz[1];
  img.rgb.resize(3 * static_cast<size_t>(img.w) * img.h);
  const unsigned char* p = px->GetPointer(0);
  for (size_t i = 0; i < img.rgb.size(); ++i)
    img.rgb[i] = p[i] / 255.0f;
  return img;
}

bool write_png(const Image& img, const std::string& path)
{
  if (img.w <= 0 || img.h <= 0 || img.rgb.size() != 3 * static_cast<size_t>(img.w) * img.h)
    return false;
  vtkNew<vtkImageData> data;
  data->SetDimensions(img.w, img.h, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* p = static_cast<unsigned char*>(data->GetScalarPointer());
  for (size_t i = 0; i < img.rgb.size(); ++i)
    p[i] = static_cast<unsigned char>(std::lround(std::clamp(img.rgb[i], 0.0f, 1.0f) * 255.0f));
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(data);
  writer->Write();
  return writer->GetErrorCode() == 0;
}

double rmse_covered(const Image& a, const Image& b, const double bg[3],
  double* covered_fraction, long* covered_pixels)
{
  if (covered_fraction)
    *covered_fraction = 0.0;
  if (covered_pixels)
    *covered_pixels = 0;
  if (a.w != b.w || a.h != b.h || a.rgb.size() != b.rgb.size())
    return -1.0;
  const double tol = 0.5 / 255.0;
  const size_t n = a.rgb.size() / 3;
  long covered = 0;
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i)
  {
    const float* pa = &a.rgb[3 * i];
    const float* pb = &b.rgb[3 * i];
    bool cov = false;
    for (int c = 0; c < 3; ++c)
      cov = cov || std::fabs(pa[c] - bg[c]) > tol || std::fabs(pb[c] - bg[c]) > tol;
    if (!cov)
      continue;
    ++covered;
    for (int c = 0; c < 3; ++c)
      sum += (double(pa[c]) - pb[c]) * (double(pa[c]) - pb[c]);
  }
  if (covered_fraction && n)
    *covered_fraction = double(covered) / double(n);
  if (covered_pixels)
    *covered_pixels = covered;
  return covered ? std::sqrt(sum / (3.0 * covered)) : 0.0;
}

const char* reference_name(Reference which)
{
  switch (which)
  {
    case Reference::RayCast:
      return "raycast";
    case Reference::ProjectedTetrahedra:
      return "projected-tetrahedra";
    case Reference::ZSweep:
      return "zsweep";
    case Reference::RayCastPartial:
      return "raycast-partial";
  }
  return "unknown";
}

vtkSmartPointer<vtkVolume> make_reference_volume(Reference which, vtkUnstructuredGrid* grid,
  const std::string& array, vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf,
  double unit_distance)
{
  vtkNew<vtkVolumeProperty> prop;
  if (which == Reference::ProjectedTetrahedra)
    prop->SetColor(ctf); // classifies at vertices; not affected by the node bug
  else
    prop->SetColor(with_opacity_nodes(ctf, pwf));
  prop->SetScalarOpacity(attenuation_of(pwf));
  prop->SetScalarOpacityUnitDistance(unit_distance);
  prop->SetInterpolationTypeToLinear();
  prop->IndependentComponentsOn();
  prop->ShadeOff();

  vtkSmartPointer<vtkUnstructuredGridVolumeMapper> mapper;
  if (which == Reference::RayCast || which == Reference::RayCastPartial)
  {
    auto m = vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
    m->AutoAdjustSampleDistancesOff(); // one ray per pixel, every frame
    m->SetImageSampleDistance(1.0f);
    if (which == Reference::RayCastPartial)
    {
      vtkNew<vtkUnstructuredGridPartialPreIntegration> exact;
      m->SetRayIntegrator(exact);
    } // else: default integrator, chosen by the mapper at render time
    mapper = m;
  }
  else if (which == Reference::ZSweep)
  {
    auto m = vtkSmartPointer<vtkUnstructuredGridVolumeZSweepMapper>::New();
    m->AutoAdjustSampleDistancesOff();
    m->SetImageSampleDistance(1.0f);
    mapper = m;
  }
  else
    mapper = vtkSmartPointer<vtkProjectedTetrahedraMapper>::New(); // OpenGL override
  mapper->SetInputData(grid);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectScalarArray(array.c_str());

  auto vol = vtkSmartPointer<vtkVolume>::New();
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  return vol;
}

vtkSmartPointer<vtkRenderWindow> make_window(int w, int h, const double bg[3],
  vtkRenderer** ren_out)
{
  auto win = vtkSmartPointer<vtkRenderWindow>::New();
  win->SetOffScreenRendering(1);
  win->SetMultiSamples(0);
  win->SetSize(w, h);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(bg[0], bg[1], bg[2]);
  win->AddRenderer(ren);
  if (ren_out)
    *ren_out = ren;
  return win;
}

double time_render(vtkRenderWindow* win)
{
  win->Render(); // warm-up: context, shaders, mapper structures, tables
  win->WaitForCompletion();
  const auto t0 = std::chrono::steady_clock::now();
  win->Render();
  win->WaitForCompletion();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Image Scene::frame(double* seconds)
{
  set_camera(this->ren, this->bounds);
  if (seconds)
    *seconds = time_render(this->win);
  else
    this->win->Render();
  return grab(this->win);
}

bool make_scene(const std::string& data_dir, const std::string& name, int size, Scene* out,
  std::string* why)
{
  if (!load_dataset(data_dir, name, &out->data, why))
    return false;
  make_tf(name == "spx" ? "sharp-peak" : "smooth", out->data.range, out->ctf, out->pwf);
  out->unit_distance = default_unit_distance(out->data.grid);
  out->data.grid->GetBounds(out->bounds);
  out->win = make_window(size, size, out->background, &out->ren);
  return true;
}

} // namespace pbvr_scene

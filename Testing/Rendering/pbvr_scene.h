// pbvr_scene: scene helpers for the image tests and the rendering benchmark:
// datasets, transfer functions, camera, read-back, image metrics and VTK
// reference volume renderers.  VTK only, no project classes.
//
// Rendering needs an X display (no EGL/OSMesa in this VTK): run under Xvfb,
// even for off-screen windows.  The executable must call vtk_module_autoinit
// for RenderingOpenGL2 and RenderingVolumeOpenGL2 so the OpenGL overrides
// (render window, projected tetrahedra, ray-cast image display) are found.
#ifndef pbvr_scene_h
#define pbvr_scene_h

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>

#include <string>
#include <vector>

class vtkDataSet;
class vtkRenderer;

namespace pbvr_scene
{

struct Dataset
{
  vtkSmartPointer<vtkUnstructuredGrid> grid; // tetrahedra only
  std::string name;                          // "spx", "bluntfin", ...
  std::string array;                         // point array to colour by (made active scalars)
  double range[2] = { 0.0, 1.0 };            // its range
};

// Reads <data_dir>/{spx.vtu, bluntfin_tets.vtu, oxygen_post_tets.vtu,
// combustor_tets.vtu} for name {"spx", "bluntfin", "oxygen", "combustor"} and
// keeps only VTK_TETRA cells.  The array is the first single-component,
// floating-point, non-constant point array: density, Density,
// StagnationEnergy (oxygen: IBlank is integer, Density constant), Density.
// Returns false with a message in *why (if non-null) on an unknown name, a
// missing or unreadable file, no tetrahedra or no usable array.
bool load_dataset(const std::string& data_dir, const std::string& name, Dataset* out,
  std::string* why);

// The distance from the centre, "distance", on n^3 cubes over [-1, 1]^3 split
// into tetrahedra (vtkDataSetTriangleFilter): a mesh the tests make
// themselves, whose level sets are spheres.
Dataset distance_field(int n);

// The main job's embedded field, Marschner-Lobb (f_M = 6, a = 0.25), on n^3
// cubes over [-1, 1]^3 split into tetrahedra, "MarschnerLobb".
Dataset marschner_lobb(int n);

// Fills ctf and pwf (old points removed) for [r0, r1], R = r1 - r0:
//  "sharp-peak":  opacity 0 except a triangle of base 0.02 R, height 0.5, at r0 + 0.6 R;
//  "smooth":      linear ramp 0 at r0 to 0.3 at r1 (5 points);
//  "narrow-peak": triangle of base 0.002 R, height 1.0, at r0 + 0.5 R.
// Colours: blue (0.230,0.299,0.754) at r0, grey-white (0.865,0.865,0.865) at
// the middle, red (0.706,0.016,0.150) at r1, linear in RGB.  An unknown
// preset gives "smooth".
void make_tf(const std::string& preset, const double range[2], vtkColorTransferFunction* ctf,
  vtkPiecewiseFunction* pwf);

// D / cbrt(number of cells), D = diagonal of the bounds (the project's
// sampling filter default); 1 for an empty data set.
double default_unit_distance(vtkDataSet* ds);

// Reproducible view: camera reset to VTK's default orientation, then
// ResetCamera(bounds), Azimuth(30), Elevation(20), OrthogonalizeViewUp,
// ResetCameraClippingRange(bounds).  Perspective, view angle 30.
void set_camera(vtkRenderer* ren, const double bounds[6]);

struct Image
{
  int w = 0, h = 0;
  std::vector<float> rgb; // 3*w*h, row-major, bottom row first, in [0, 1]
};

// Reads back the last rendered frame (8-bit back buffer, no re-render).
Image grab(vtkRenderWindow* win);

// 8-bit RGB PNG; false on an empty image or a write error.
bool write_png(const Image& img, const std::string& path);

// RMSE (mean over covered pixels x 3 channels, [0, 1] units) over pixels where
// a or b differs from bg by more than 0.5/255 in any channel.  0 when nothing
// is covered, -1 when the sizes differ.  The out parameters may be null.
double rmse_covered(const Image& a, const Image& b, const double bg[3],
  double* covered_fraction, long* covered_pixels);

// VTK reference renderers: emission-absorption, no shading, linear
// interpolation, point scalars, the given TF and ScalarOpacityUnitDistance.
// VTK takes opacity / unit_distance as the attenuation coefficient (so the
// alpha over one unit distance is 1 - exp(-opacity)); the volumes get
// -ln(1 - alpha) of pwf (at its nodes and 512 uniform points), so that alpha
// is the opacity over one unit distance, as in ParaView and PBVR.
//  RayCast: vtkUnstructuredGridVolumeRayCastMapper (Bunyk), its default
//    integrator: vtkUnstructuredGridPreIntegration for point scalars (a
//    128 x 128 x 256 table; scalars quantised to 1/127 of the data range, so
//    it loses most of "narrow-peak").  One ray per pixel.
//  ProjectedTetrahedra: vtkProjectedTetrahedraMapper (OpenGL); no integrator:
//    classifies at the vertices (8-bit RGBA) and interpolates over each tet's
//    thickness, so peaks between vertex values are missed; centroid depth
//    sort, wrong order on non-convex meshes (SPX).
//  ZSweep: vtkUnstructuredGridVolumeZSweepMapper, default integrator
//    (vtkUnstructuredGridPreIntegration too).  Very slow on big meshes (Blunt
//    Fin: ~20 s at 256x256, >500 s at 512x512): callers decide what to skip.
//  RayCastPartial: the ray caster with vtkUnstructuredGridPartialPreIntegration,
//    exact for piecewise-linear TFs, 1.5-5x slower; use it for "narrow-peak".
// All but ProjectedTetrahedra get a copy of ctf with extra nodes at the
// opacity nodes (VTK 9.2 bug workaround, see the .cxx): later edits of ctf or
// pwf do not reach those volumes.
enum class Reference
{
  RayCast,
  ProjectedTetrahedra,
  ZSweep,
  RayCastPartial
};
const char* reference_name(Reference which);
vtkSmartPointer<vtkVolume> make_reference_volume(Reference which, vtkUnstructuredGrid* grid,
  const std::string& array, vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf,
  double unit_distance);

// Off-screen w x h window, no multisampling, one renderer with background bg
// (returned in *ren_out if non-null; owned by the window).
vtkSmartPointer<vtkRenderWindow> make_window(int w, int h, const double bg[3],
  vtkRenderer** ren_out);

// Renders once (warm-up), then returns the wall-clock seconds of a second
// Render() including WaitForCompletion (glFinish).
double time_render(vtkRenderWindow* win);

// A dataset as the ray-caster test and the rendering benchmark show it: the
// TF they give it (SPX: "sharp-peak"; the others: "smooth"), its default unit
// distance, its bounds, and a size x size off-screen window over black.
struct Scene
{
  Dataset data;
  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  double unit_distance = 1.0;
  double bounds[6] = { 0, 0, 0, 0, 0, 0 };
  double background[3] = { 0, 0, 0 };
  vtkSmartPointer<vtkRenderWindow> win;
  vtkRenderer* ren = nullptr; // owned by win

  // A frame of what the renderer holds, with the fixed camera (set_camera);
  // with seconds, the time of a second render (time_render).
  Image frame(double* seconds = nullptr);
};

// Fills *out for load_dataset's name; false with *why as load_dataset.
bool make_scene(const std::string& data_dir, const std::string& name, int size, Scene* out,
  std::string* why);

} // namespace pbvr_scene

#endif

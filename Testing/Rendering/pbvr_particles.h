// pbvr_particles: the PBVR side of the image tests and the rendering
// benchmark: sample a grid with vtkPBVRSamplingFilter and put the
// particles in a vtkVolume with vtkPBVRParticleMapper.
#ifndef pbvr_particles_h
#define pbvr_particles_h

#include <vtkPolyData.h>
#include "pbvr_method.h"
#include <vtkSmartPointer.h>
#include <vtkVolume.h>

#include <string>
#include <vector>

class vtkColorTransferFunction;
class vtkPBVRParticleMapper;
class vtkPiecewiseFunction;
class vtkUnstructuredGrid;

namespace pbvr_particles
{
struct Sampling
{
  int method = PBVR_EXACT; // a pbvr_method (Filters/Core/pbvr_method.h)
  int repeat = 144;      // R
  int resolution = 512;  // P: l = D / P
  int seed = 0;
  bool normals = false;
  double unit_distance = 0.0; // 0: the filter's default
  int pregenerated = 0;       // LAYERED's N; 0: the filter's default
};

// The particles of grid's point array with the TF, as the filter makes them.
vtkSmartPointer<vtkPolyData> sample(vtkUnstructuredGrid* grid, const std::string& array,
  vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf, const Sampling& how);

// A volume rendering particles with a new vtkPBVRParticleMapper (returned in
// *mapper_out, owned by the volume), shading off.
vtkSmartPointer<vtkVolume> make_volume(vtkDataObject* particles, vtkPBVRParticleMapper** mapper_out);

// Particles made by hand, laid out as the filter lays them out: points
// (x, y, z per particle) sorted by pass, one colour for all, the pass offsets
// (R + 1) and the side l in field data.
vtkSmartPointer<vtkPolyData> by_hand(const std::vector<float>& xyz, const unsigned char rgb[3],
  const std::vector<vtkIdType>& offsets, double side);

const char* method_name(int method);
}

#endif

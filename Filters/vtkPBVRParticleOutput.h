/* The core's particles of one block as the filter's vtkPolyData output
 * (the contract is vtkPBVRParticleFields.h):
 *  - point data: float32 points and the scalar (the core's arrays, already
 *    in pass order, taken without a copy), uint8 Colors mapped from the
 *    plan's colour table (MapColors), float32 Normals, and with several
 *    processes each particle's Pass and Level (ParaView appends the ranks'
 *    outputs before it renders them, which breaks the pass order);
 *  - every array's value ranges, set as ParaView's data information reads
 *    them, so that it does not scan the particles again (5 s per 10 million
 *    particles on this build);
 *  - field data recording how the particles were made. */
#ifndef vtkPBVRParticleOutput_h
#define vtkPBVRParticleOutput_h

#include "vtkType.h"

extern "C"
{
#include "pbvr_sampler.h"
}

#include <vector>

class vtkPolyData;
struct vtkPBVRScenePlan;

/* What the field data records of one block's run besides the plan. */
struct vtkPBVRBlockRecord
{
  const char* Method = "";   /* its label */
  vtkIdType Tets = 0;        /* the block's tets */
  pbvr_stats Stats{};
  double Seconds[3] = { 0, 0, 0 }; /* conversion, sampling, packing */
  int RequestedRepeatLevel = 0;
  bool MeshReused = false;        /* the kept mesh served as it was */
  bool MeshStructureKept = false; /* its structure kept, the arrays read again */
  int Seed = 0;
  int PregeneratedParticles = 0; /* 0 unless LAYERED */
  double Delta = 0.0;
};

/* Moves `parts` (emptied) into `out`'s points and point data; returns the
 * pass offsets (K R + 1, by level then pass). */
std::vector<vtkIdType> vtkPBVRPackParticles(pbvr_particles& parts, const vtkPBVRScenePlan& plan,
  bool mapColors, int threads, vtkPolyData* out);

/* Writes the block's field data. */
void vtkPBVRRecordParticles(const vtkPBVRScenePlan& plan, const vtkPBVRBlockRecord& record,
  const std::vector<vtkIdType>& offsets, vtkPolyData* out);

#endif

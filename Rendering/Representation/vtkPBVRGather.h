/* Every rank's PBVR particles on every rank: the raw arrays moved with MPI
 * all-gathers (ParaView's own delivery to all ranks marshals them through
 * the legacy VTK format, several times slower). */
#ifndef vtkPBVRGather_h
#define vtkPBVRGather_h

#include "vtkSmartPointer.h"

class vtkDataObject;
class vtkMultiProcessController;
class vtkPolyData;

/* The particles of `input` (a vtkPolyData, or a composite dataset of them)
 * of every rank, in rank order: points, the float32 point array `scalars`
 * (may be null), Colors, Normals and PBVRPass where every rank that has
 * particles has them, and the field data the mapper reads (the particle
 * side and R). Collective: every rank calls it. */
vtkSmartPointer<vtkPolyData> vtkPBVRGatherParticles(
  vtkMultiProcessController* c, vtkDataObject* input, const char* scalars);

#endif

/* Under MPI, how the PBVR representation's ranks draw the particles:
 * gathered (every rank holds every particle and draws them all) or
 * composited (each holds its own; their passes are composited by depth,
 * pass by pass). A cost model chooses, unless the user forces either.
 * The constants are measured on a 2-core machine (docs/parallel-rendering.md). */
#ifndef vtkPBVRParallelChoice_h
#define vtkPBVRParallelChoice_h

#include <string>

class vtkDataObject;
class vtkMultiProcessController;

enum vtkPBVRParallelMode
{
  PBVR_PARALLEL_AUTOMATIC = 0,
  PBVR_PARALLEL_GATHER = 1,
  PBVR_PARALLEL_COMPOSITE = 2
};

/* What the model weighs, the same on every rank. */
struct vtkPBVRParallelScene
{
  double Particles = 0;         /* every rank's together */
  double MostOnOneRank = 0;     /* the largest rank's own */
  double BytesPerParticle = 0;  /* of the arrays a gather moves */
  int Ranks = 1;
  double Passes = 0;            /* R */
  double Pixels = 0;            /* of the view */
  double FramesPerChange = 1;   /* frames drawn between the last two data changes */
  bool GPU = false;             /* RenderPath chose OpenGL for the last frame (a GPU) */
  double Bounds[6] = { 1, -1, 1, -1, 1, -1 }; /* every rank's particles' */
};

/* Reduces this rank's particles (`own`: a vtkPolyData or a composite of
 * them, with their bounds own_bounds) and the observed frames over the
 * ranks. Collective. */
vtkPBVRParallelScene vtkPBVRShareParallelScene(vtkMultiProcessController* c, vtkDataObject* own,
  const double own_bounds[6], const char* scalars, double pixels, double framesPerChange, bool gpu);

/* The model's estimates, in seconds: a gather's one-time cost, and a frame
 * gathered or composited, on the slowest rank. */
struct vtkPBVRParallelCost
{
  double Gather = 0, GatheredFrame = 0, CompositedFrame = 0;
};
vtkPBVRParallelCost vtkPBVRParallelEstimate(const vtkPBVRParallelScene& s);

/* True to composite: forced by mode, or where the gathered particles would
 * exceed budgetBytes on a rank, or where the frames until the next data
 * change cost less composited than the gather and its frames:
 *   F · composited frame < gather + F · gathered frame.
 * *why says which, in words. */
bool vtkPBVRChooseComposite(
  int mode, double budgetBytes, const vtkPBVRParallelScene& s, std::string* why);

#endif

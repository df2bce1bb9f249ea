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

/* What a gather and a frame cost, in seconds a byte or a particle, as
 * measured on this rank's last gather and frames (0: not measured yet; the
 * model then takes its constants). */
struct vtkPBVRParallelRates
{
  double GatherPerByte = 0;          /* a gather's time over the bytes this rank received */
  double GatheredPerParticle = 0;    /* a gathered still frame over every particle */
  double CompositedPerParticle = 0;  /* a composited still frame over the most on a rank */
};

/* What the model weighs, the same on every rank. */
struct vtkPBVRParallelScene
{
  double Particles = 0;         /* every rank's together */
  double MostOnOneRank = 0;     /* the largest rank's own */
  double LeastOnOneRank = 0;    /* the smallest rank's own: it receives the most in a gather */
  double BytesPerParticle = 0;  /* of the arrays a gather moves */
  int Ranks = 1;
  double Passes = 0;            /* R */
  double Pixels = 0;            /* of the view */
  double FramesPerChange = 1;   /* frames drawn between the last two data changes */
  bool GPU = false;             /* RenderPath chose OpenGL for the last frame (a GPU) */
  double Bounds[6] = { 1, -1, 1, -1, 1, -1 }; /* every rank's particles' */
  vtkPBVRParallelRates Rates;   /* the slowest rank's measured rates */
};

/* Reduces this rank's particles (`own`: a vtkPolyData or a composite of
 * them, with their bounds own_bounds), the observed frames and this rank's
 * measured rates (the slowest rank's are kept) over the ranks. Collective. */
vtkPBVRParallelScene vtkPBVRShareParallelScene(vtkMultiProcessController* c, vtkDataObject* own,
  const double own_bounds[6], const char* scalars, double pixels, double framesPerChange, bool gpu,
  const vtkPBVRParallelRates& measured);

/* The model's estimates, in seconds: a gather's one-time cost (every rank
 * ends up with every particle: the rank with the fewest receives the
 * most), and a frame gathered or composited, on the slowest rank; each
 * from its measured rate where there is one, else from the constants. */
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

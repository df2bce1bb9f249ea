/* The PBVR representation's particles of each time step (private to it).
 *
 * A time series is sampled once a step: each step's kept particles, with
 * what the representation needs to draw them again (the view they were
 * sampled for, R, P, the grid's bounds), are kept here under the step's
 * time, so that a step shown again (the animation played again, the time
 * spin box stepped back) is drawn without reading or sampling its grid.
 * Within a budget of bytes: the step used longest ago goes first. Anything
 * but the time that changes the particles (a transfer-function edit, a
 * setting, the data upstream, a camera that asks for another sampling)
 * empties it: the representation calls Clear.
 */
#ifndef vtkPBVRStepCache_h
#define vtkPBVRStepCache_h

#include "vtkPBVRViewSampling.h"
#include "vtkSmartPointer.h"

#include <cstdint>
#include <map>

class vtkDataObject;

class vtkPBVRStepCache
{
public:
  struct Step
  {
    vtkSmartPointer<vtkDataObject> Sampled; /* the sampler's output, a shallow copy */
    vtkPBVRViewSampling View;               /* what the sampling used and saw */
    double DataBounds[6] = { 0, 0, 0, 0, 0, 0 };
    int RepeatLevel = 0, ImageResolution = 0;
    double CellFraction = 1.0;
    double Bytes = 0.0;
    uint64_t LastUse = 0;
  };

  /* The most bytes kept (0: nothing is kept). */
  void SetBudget(double bytes);
  double GetBudget() const { return this->Budget; }
  /* The step kept for `time`, marked as used now; nullptr when none. */
  const Step* Find(double time);
  /* Keeps `step` for `time` (its Bytes counted from its particles), in
   * place of one kept there, then lets the steps used longest ago go until
   * the rest fit the budget; a step larger than the budget is not kept. */
  void Keep(double time, Step step);
  void Clear() { this->Steps.clear(); }
  int Size() const { return static_cast<int>(this->Steps.size()); }
  double Bytes() const;

private:
  void FitBudget();

  std::map<double, Step> Steps;
  double Budget = 0.0;
  uint64_t Clock = 0;
};

#endif

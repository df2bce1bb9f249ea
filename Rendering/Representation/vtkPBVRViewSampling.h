/* What the view asks of the PBVR representation's sampling (private to it).
 *
 * At the start of a still frame the representation compares what was sampled with
 * what the camera needs (pbvr_view.h): the grid is sampled again when a
 * particle in view is drawn larger than Factor pixels, when every one in
 * view is smaller than 1 / Factor pixels (the view zoomed out), or when
 * part of the grid in view lies outside the region sampled. The region is
 * the view widened by Margin times its half extents on each side, so that
 * small pans reuse the particles; the particles are sized for the camera
 * (pbvr_sizing: about one pixel at each cell's depth). Until a still frame
 * has shown a camera (the first sampling comes before ParaView resets it)
 * the grid is sampled whole at l = D / P.
 */
#ifndef vtkPBVRViewSampling_h
#define vtkPBVRViewSampling_h

#include "pbvr_view.h"

#include <string>
#include <vector>

class vtkMultiProcessController;
class vtkPBVRSamplingFilter;
class vtkPVRenderView;

class vtkPBVRViewSampling
{
public:
  /* The view's camera and image as the core reads them; false when it has none. */
  static bool CameraOf(vtkPVRenderView* view, pbvr_camera& camera);
  /* Rank 0's camera (and whether it has one) on every rank of c. */
  static void Share(vtkMultiProcessController* c, pbvr_camera& camera, int& seen);

  /* The camera of the last still frame, for the next sampling. */
  void See(const pbvr_camera& camera)
  {
    this->Seen = camera;
    this->HasSeen = true;
  }
  /* Sets the filter's view for the next sampling: the camera seen (or the
   * whole grid before one), sized for it when `sized`. */
  void Apply(vtkPBVRSamplingFilter* filter, bool sized, double margin);
  /* After the filter executed: what it sampled, as its plan says (the
   * side l = D / P, or the sizing it chose). */
  void Sampled(vtkPBVRSamplingFilter* filter);
  /* What `other` last sampled, as if this one had sampled it (the camera
   * seen stays this one's): for particles sampled earlier and kept. */
  void TakeSampled(const vtkPBVRViewSampling& other)
  {
    const pbvr_camera seen = this->Seen;
    const bool hasSeen = this->HasSeen;
    *this = other;
    this->Seen = seen;
    this->HasSeen = hasSeen;
  }
  /* Whether `now` needs another sampling (and why, in words); sides gets the
   * smallest and largest particle side in view, in pixels. Without `sized`
   * (the side is fixed) only cells entering the view count. The camera
   * last sampled for is never stale. */
  bool Stale(const pbvr_camera& now, bool sized, double factor, std::string& why,
    double sides[2]) const;
  /* The smallest and largest particle side in view now, in pixels (0 0: none in view). */
  void Sides(const pbvr_camera& now, double sides[2]) const;

private:
  bool Compare(const pbvr_camera& now, pbvr_view_check& v) const;

  pbvr_camera Seen{};
  bool HasSeen = false;
  /* What the last sampling used. */
  bool HasSampled = false;
  bool UsedCamera = false, UsedSizing = false;
  pbvr_camera Camera{};
  std::vector<double> Planes;
  double Box[6] = { 0, 0, 0, 0, 0, 0 };
  double Side = 0.0; /* the table's side: D with sizing, else l */
  pbvr_sizing Sizing{};
  int Coarsening = 0; /* levels the budget coarsened the particles by: they may be that much larger */
};

#endif

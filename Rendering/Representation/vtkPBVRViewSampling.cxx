#include "vtkPBVRViewSampling.h"

#include "vtkCamera.h"
#include "vtkMultiProcessController.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPBVRScenePlan.h"
#include "vtkPVRenderView.h"
#include "vtkRenderer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

bool vtkPBVRViewSampling::CameraOf(vtkPVRenderView* view, pbvr_camera& c)
{
  vtkCamera* camera = view ? view->GetActiveCamera() : nullptr;
  if (!camera)
    return false;
  camera->GetPosition(c.eye);
  camera->GetFocalPoint(c.focal);
  camera->GetViewUp(c.up);
  c.parallel = camera->GetParallelProjection() ? 1 : 0;
  c.view_angle = camera->GetViewAngle();
  c.parallel_scale = camera->GetParallelScale();
  /* Particles nearer than the near plane are not drawn: none is sized for
   * less, nor for less than a thousandth of the distance to the focal point. */
  c.near_depth = std::max(camera->GetClippingRange()[0], 1e-3 * camera->GetDistance());
  c.width = view->GetSize()[0];
  c.height = view->GetSize()[1];
  double planes[16];
  return c.width > 0 && c.height > 0 && pbvr_camera_planes(&c, 0.0, planes);
}

void vtkPBVRViewSampling::Share(vtkMultiProcessController* c, pbvr_camera& cam, int& seen)
{
  double v[16];
  std::copy(cam.eye, cam.eye + 3, v);
  std::copy(cam.focal, cam.focal + 3, v + 3);
  std::copy(cam.up, cam.up + 3, v + 6);
  v[9] = cam.parallel;
  v[10] = cam.view_angle;
  v[11] = cam.parallel_scale;
  v[12] = cam.near_depth;
  v[13] = cam.width;
  v[14] = cam.height;
  v[15] = seen;
  c->Broadcast(v, 16, 0);
  std::copy(v, v + 3, cam.eye);
  std::copy(v + 3, v + 6, cam.focal);
  std::copy(v + 6, v + 9, cam.up);
  cam.parallel = static_cast<int>(v[9]);
  cam.view_angle = v[10];
  cam.parallel_scale = v[11];
  cam.near_depth = v[12];
  cam.width = static_cast<int>(v[13]);
  cam.height = static_cast<int>(v[14]);
  seen = static_cast<int>(v[15]);
}

void vtkPBVRViewSampling::Apply(vtkPBVRSamplingFilter* f, bool sized, double margin)
{
  this->UsedCamera = this->HasSeen;
  this->UsedSizing = false;
  this->Planes.clear();
  f->ClearCameraSizing();
  if (!this->HasSeen)
  {
    f->SetViewPlanes(0, nullptr);
    return;
  }
  this->Camera = this->Seen;
  this->Planes.resize(16);
  pbvr_camera_planes(&this->Camera, margin, this->Planes.data());
  f->SetViewPlanes(4, this->Planes.data());
  pbvr_sizing z;
  if (sized && pbvr_camera_sizing(&this->Camera, &z))
  {
    f->SetCameraSizing(z.eye, z.dir, z.per_depth, z.pixel);
    this->UsedSizing = true;
  }
}

void vtkPBVRViewSampling::Sampled(vtkPBVRSamplingFilter* f)
{
  const vtkPBVRScenePlan* plan = f->GetLastPlan();
  const double none[6] = { 0, -1, 0, -1, 0, -1 };
  const double* b = plan ? plan->Bounds : none;
  for (int k = 0; k < 3; ++k)
  {
    this->Box[k] = b[2 * k];
    this->Box[3 + k] = b[2 * k + 1];
  }
  this->HasSampled = plan && b[1] >= b[0];
  this->Side = plan ? plan->ParticleSide : 0.0;
  /* What the filter chose: the ladder's levels, fitted to the scene's box
   * and coarsened by the budget. */
  this->UsedSizing = this->UsedSizing && plan && plan->Sized;
  this->Coarsening = this->UsedSizing ? plan->Coarsening : 0;
  if (this->UsedSizing)
    this->Sizing = plan->Sizing;
}

bool vtkPBVRViewSampling::Compare(const pbvr_camera& now, pbvr_view_check& v) const
{
  if (!this->HasSampled || !(this->Side > 0.0))
    return false;
  pbvr_view_compare(this->Box, this->Side, this->UsedSizing ? &this->Sizing : nullptr,
    this->Planes.empty() ? nullptr : this->Planes.data(), static_cast<int>(this->Planes.size() / 4),
    &now, &v);
  return v.visible != 0;
}

void vtkPBVRViewSampling::Sides(const pbvr_camera& now, double sides[2]) const
{
  pbvr_view_check v;
  const bool seen = this->Compare(now, v);
  sides[0] = seen ? v.side_min : 0.0;
  sides[1] = seen ? v.side_max : 0.0;
}

bool vtkPBVRViewSampling::Stale(
  const pbvr_camera& now, bool sized, double factor, std::string& why, double sides[2]) const
{
  pbvr_view_check v;
  const bool seen = this->Compare(now, v);
  sides[0] = seen ? v.side_min : 0.0;
  sides[1] = seen ? v.side_max : 0.0;
  if (!seen)
    return false;
  std::ostringstream s;
  s.precision(3);
  const pbvr_camera& c = this->Camera;
  const bool same = this->UsedCamera && std::equal(now.eye, now.eye + 3, c.eye) &&
    std::equal(now.focal, now.focal + 3, c.focal) && std::equal(now.up, now.up + 3, c.up) &&
    now.parallel == c.parallel && now.view_angle == c.view_angle &&
    now.parallel_scale == c.parallel_scale && now.width == c.width && now.height == c.height;
  if (same)
    return false;
  if (v.entered)
    s << "cells entered the view";
  else if (!sized)
    return false;
  else if (v.side_max > factor * std::pow(2.0, 0.5 * this->Coarsening)) /* the budget's allowance */
    s << "particles in view up to " << v.side_max << " pixels";
  else if (v.side_max < 1.0 / factor)
    s << "particles in view under " << v.side_max << " pixels";
  why = s.str();
  return !why.empty();
}

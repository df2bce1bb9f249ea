/* The camera's needs (pbvr_view.h): the planes of its view, its pixel
 * sizes, and the comparison of particles sampled for one view with what
 * another needs:
 * - a perspective camera's planes hold a point just inside the view's top
 *   edge and not one just outside, and hold it with a margin of 10 %; a
 *   point behind the eye is outside; a parallel camera's likewise;
 * - a pixel at depth z is 2 z tan(angle / 2) / height;
 * - particles sampled for the same camera measure within 2^(1/4) of a
 *   pixel, over the box [-1, 1]^3, and none of the box entered the view;
 * - zoomed 4 times (a quarter of the view angle) they measure 4 times
 *   more, and a pan of the zoomed view brings part of the box in;
 * - a box behind the camera is not visible; a degenerate camera is refused.
 */
#include "pbvr_test.h"
#include "pbvr_view.h"

#include <math.h>
#include <omp.h>

static int in(const double* planes, int n, double x, double y, double z)
{
  for (int j = 0; j < n; ++j)
    if (planes[4 * j] * x + planes[4 * j + 1] * y + planes[4 * j + 2] * z + planes[4 * j + 3] < 0)
      return 0;
  return 1;
}

int main(void)
{
  pbvr_camera cam = { { 0, 0, 5 }, { 0, 0, 0 }, { 0, 1, 0 }, 0, 30.0, 1.0, 0.1, 200, 100 };
  double planes[16], wide[16];
  CHECK(pbvr_camera_planes(&cam, 0.0, planes));
  CHECK(pbvr_camera_planes(&cam, 0.1, wide));
  const double top = 5.0 * tan(15.0 * M_PI / 180.0);
  CHECK(in(planes, 4, 0, 0, 0));
  CHECK(in(planes, 4, 0, 0.99 * top, 0) && !in(planes, 4, 0, 1.01 * top, 0));
  CHECK(in(planes, 4, 1.98 * top, 0, 0) && !in(planes, 4, 2.02 * top, 0, 0)); /* aspect 2 */
  CHECK(in(wide, 4, 0, 1.09 * top, 0) && !in(wide, 4, 0, 1.11 * top, 0));
  CHECK(!in(planes, 4, 0, 0, 6));

  pbvr_sizing z;
  CHECK(pbvr_camera_sizing(&cam, &z));
  CHECK_DBL(z.per_depth, 2.0 * tan(15.0 * M_PI / 180.0) / 100.0);
  CHECK_DBL(z.pixel, z.per_depth * 0.1);
  CHECK_DBL(z.dir[2], -1.0);

  /* Sampled for this camera. */
  const double box[6] = { -1, -1, -1, 1, 1, 1 };
  const double l = 2.0 * sqrt(3.0);
  pbvr_sizing_fit(&z, l, box);
  pbvr_view_check v;
  pbvr_view_compare(box, l, &z, wide, 4, &cam, &v);
  printf("same camera: sides %.3f to %.3f pixels\n", v.side_min, v.side_max);
  CHECK(v.visible && !v.entered);
  CHECK(v.side_max <= pow(2.0, 0.25) + 1e-9 && v.side_min >= pow(2.0, -0.25) - 1e-9);

  /* What the check costs (printed, not asserted: it runs once a still frame). */
  const double t0 = omp_get_wtime();
  for (int k = 0; k < 1000; ++k)
    pbvr_view_compare(box, l, &z, wide, 4, &cam, &v);
  printf("pbvr_view_compare: %.1f microseconds a call\n", (omp_get_wtime() - t0) * 1e3);

  /* Zoomed 4 times. */
  pbvr_camera zoom = cam;
  zoom.view_angle = 2.0 * atan(tan(15.0 * M_PI / 180.0) / 4.0) * 180.0 / M_PI;
  pbvr_view_compare(box, l, &z, wide, 4, &zoom, &v);
  printf("zoomed 4 times: sides %.3f to %.3f pixels\n", v.side_min, v.side_max);
  CHECK(v.visible && !v.entered);
  CHECK(v.side_max > 4.0 * pow(2.0, -0.25) - 1e-9 && v.side_max <= 4.0 * pow(2.0, 0.25) + 1e-9);
  /* The zoomed view sampled, then panned half a box to the right. */
  double zoomed[16];
  CHECK(pbvr_camera_planes(&zoom, 0.1, zoomed));
  pbvr_sizing zz;
  CHECK(pbvr_camera_sizing(&zoom, &zz));
  pbvr_sizing_fit(&zz, l, box);
  pbvr_view_compare(box, l, &zz, zoomed, 4, &zoom, &v);
  CHECK(!v.entered && v.side_max <= pow(2.0, 0.25) + 1e-9);
  pbvr_camera pan = zoom;
  pan.eye[0] = pan.focal[0] = 0.5;
  pbvr_view_compare(box, l, &zz, zoomed, 4, &pan, &v);
  CHECK(v.visible && v.entered);

  /* Parallel: one side everywhere. */
  pbvr_camera par = cam;
  par.parallel = 1;
  par.parallel_scale = 2.0;
  CHECK(pbvr_camera_planes(&par, 0.0, planes));
  CHECK(in(planes, 4, 3.9, 1.9, -100) && !in(planes, 4, 0, 2.1, 0) && in(planes, 4, 0, 0, 50));
  pbvr_view_compare(box, 0.04, NULL, NULL, 0, &par, &v);
  CHECK_DBL(v.side_max, 0.04 / (4.0 / 100.0));
  CHECK_DBL(v.side_min, v.side_max);

  /* Nothing in view; degenerate cameras. */
  const double behind[6] = { -1, -1, 6, 1, 1, 8 };
  pbvr_view_compare(behind, l, &z, NULL, 0, &cam, &v);
  CHECK(!v.visible && !v.entered);
  pbvr_camera bad = cam;
  bad.focal[2] = 5;
  CHECK(!pbvr_camera_planes(&bad, 0.0, planes) && !pbvr_camera_sizing(&bad, &z));
  bad = cam;
  bad.up[0] = 0, bad.up[1] = 0, bad.up[2] = 1;
  CHECK(!pbvr_camera_planes(&bad, 0.0, planes));
  bad = cam;
  bad.height = 0;
  CHECK(!pbvr_camera_sizing(&bad, &z));
  PBVR_TEST_END();
}

#include "pbvr_view.h"

#include <math.h>
#include <string.h>

static double dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross(const double* a, const double* b, double* c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static int normalize(double* a)
{
  double n = sqrt(dot(a, a));
  if (!(n > 0.0) || !isfinite(n))
    return 0;
  for (int c = 0; c < 3; ++c)
    a[c] /= n;
  return 1;
}

/* The camera's unit frame: view direction, right and up. */
static int frame(const pbvr_camera* cam, double dir[3], double right[3], double up[3])
{
  for (int c = 0; c < 3; ++c)
    dir[c] = cam->focal[c] - cam->eye[c];
  if (!normalize(dir))
    return 0;
  cross(dir, cam->up, right);
  if (!normalize(right))
    return 0;
  cross(right, dir, up);
  return cam->width > 0 && cam->height > 0;
}

/* Half the view's height at unit depth (perspective) or its half height (parallel). */
static double half_height(const pbvr_camera* cam)
{
  return cam->parallel ? cam->parallel_scale : tan(0.5 * cam->view_angle * M_PI / 180.0);
}

int pbvr_camera_planes(const pbvr_camera* cam, double margin, double planes[16])
{
  double dir[3], right[3], up[3];
  if (!frame(cam, dir, right, up))
    return 0;
  const double h = half_height(cam) * (1.0 + margin);
  const double w = h * (double)cam->width / (double)cam->height;
  if (!(h > 0.0) || !isfinite(h))
    return 0;
  /* Left, right, bottom, top: the inward normal n and a point of the plane. */
  for (int k = 0; k < 4; ++k)
  {
    const double* axis = k < 2 ? right : up;
    const double sign = (k % 2 == 0) ? 1.0 : -1.0;
    const double extent = k < 2 ? w : h;
    double* pl = planes + 4 * k;
    double point[3];
    for (int c = 0; c < 3; ++c)
    {
      if (cam->parallel)
      {
        pl[c] = sign * axis[c];                          /* n = ±axis */
        point[c] = cam->eye[c] - sign * extent * axis[c]; /* the edge of the view */
      }
      else
      {
        pl[c] = extent * dir[c] + sign * axis[c]; /* through the eye, along dir ∓ extent axis */
        point[c] = cam->eye[c];
      }
    }
    pl[3] = -dot(pl, point);
  }
  return 1;
}

int pbvr_camera_sizing(const pbvr_camera* cam, pbvr_sizing* z)
{
  double dir[3], right[3], up[3];
  memset(z, 0, sizeof(*z));
  if (!frame(cam, dir, right, up))
    return 0;
  const double pixel = 2.0 * half_height(cam) / (double)cam->height;
  for (int c = 0; c < 3; ++c)
  {
    z->eye[c] = cam->eye[c];
    z->dir[c] = dir[c];
  }
  z->per_depth = cam->parallel ? 0.0 : pixel;
  z->pixel = cam->parallel ? pixel : pixel * cam->near_depth;
  return z->pixel > 0.0 && isfinite(z->pixel);
}

static int inside(const double* planes, int n, const double x[3], double tolerance)
{
  for (int j = 0; j < n; ++j)
    if (dot(planes + 4 * j, x) + planes[4 * j + 3] < -tolerance)
      return 0;
  return 1;
}

/* The particle side in pixels now at x. */
static double side_at(double l, const pbvr_sizing* sampled, const pbvr_sizing* now, const double x[3])
{
  const double side = sampled ? l * pow(2.0, -0.5 * pbvr_sizing_level(sampled, l, x)) : l;
  return side / pbvr_sizing_pixel(now, x);
}

/* x is in view now: counted, with its particle side. */
static void seen_at(pbvr_view_check* out, double l, const pbvr_sizing* sampled,
  const pbvr_sizing* now, const double x[3])
{
  const double s = side_at(l, sampled, now, x);
  out->visible = 1;
  out->side_max = s > out->side_max ? s : out->side_max;
  out->side_min = s < out->side_min ? s : out->side_min;
}

void pbvr_view_compare(const double box[6], double l, const pbvr_sizing* sampled,
  const double* sampled_planes, int n_sampled, const pbvr_camera* cam, pbvr_view_check* out)
{
  memset(out, 0, sizeof(*out));
  out->side_min = INFINITY;
  double view[16];
  pbvr_sizing now;
  if (!pbvr_camera_planes(cam, 0.0, view) || !pbvr_camera_sizing(cam, &now))
    return;
  /* The box and the view as ten planes; the corners of their intersection
   * are the points where three of them meet inside all the others. */
  double all[40];
  memcpy(all, view, sizeof(view));
  for (int c = 0; c < 3; ++c)
  {
    double* lo = all + 16 + 8 * c;
    double* hi = lo + 4;
    memset(lo, 0, 8 * sizeof(double));
    lo[c] = 1.0;
    lo[3] = -box[c];
    hi[c] = -1.0;
    hi[3] = box[3 + c];
  }
  double size = 0.0;
  for (int c = 0; c < 3; ++c)
    size += (box[3 + c] - box[c]) * (box[3 + c] - box[c]);
  const double tolerance = 1e-8 * (sqrt(size) + fabs(box[0]) + fabs(box[1]) + fabs(box[2]));
  for (int a = 0; a < 10; ++a)
    for (int b = a + 1; b < 10; ++b)
      for (int d = b + 1; d < 10; ++d)
      {
        const double *p = all + 4 * a, *q = all + 4 * b, *r = all + 4 * d;
        double qr[3], rp[3], pq[3];
        cross(q, r, qr);
        cross(r, p, rp);
        cross(p, q, pq);
        const double det = dot(p, qr);
        if (fabs(det) < 1e-12 * sqrt(dot(p, p) * dot(q, q) * dot(r, r)))
          continue;
        double x[3];
        for (int c = 0; c < 3; ++c)
          x[c] = -(p[3] * qr[c] + q[3] * rp[c] + r[3] * pq[c]) / det;
        if (!inside(all, 10, x, tolerance))
          continue;
        if (n_sampled > 0 && !inside(sampled_planes, n_sampled, x, tolerance))
          out->entered = 1;
        seen_at(out, l, sampled, &now, x);
      }
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k)
      {
        const double x[3] = { box[0] + (box[3] - box[0]) * (i + 0.5) / 8.0,
          box[1] + (box[4] - box[1]) * (j + 0.5) / 8.0, box[2] + (box[5] - box[2]) * (k + 0.5) / 8.0 };
        if (inside(view, 4, x, 0.0))
          seen_at(out, l, sampled, &now, x);
      }
  if (!out->visible)
    out->side_min = 0.0;
}

/* The plane's value at a point. */
static double plane_at(const double* pl, const double x[3])
{
  return pl[0] * x[0] + pl[1] * x[1] + pl[2] * x[2] + pl[3];
}

/* The plane's least (top = 0) or greatest (top = 1) value over the box. */
static double plane_over_box(const double* pl, const double* box, int top)
{
  const double x[3] = { (pl[0] >= 0.0) == top ? box[3] : box[0],
    (pl[1] >= 0.0) == top ? box[4] : box[1], (pl[2] >= 0.0) == top ? box[5] : box[2] };
  return plane_at(pl, x);
}

int pbvr_planes_points_outside(const double* planes, int count, const double v[4][3])
{
  for (int j = 0; j < count; ++j)
  {
    const double* pl = planes + 4 * j;
    if (plane_at(pl, v[0]) < 0.0 && plane_at(pl, v[1]) < 0.0 && plane_at(pl, v[2]) < 0.0 &&
      plane_at(pl, v[3]) < 0.0)
      return 1;
  }
  return 0;
}

int pbvr_planes_box_outside(const double* planes, int count, const double box[6])
{
  for (int j = 0; j < count; ++j)
    if (plane_over_box(planes + 4 * j, box, 1) < 0.0)
      return 1;
  return 0;
}

int pbvr_planes_box_inside(const double* planes, int count, const double box[6])
{
  for (int j = 0; j < count; ++j)
    if (plane_over_box(planes + 4 * j, box, 0) < 0.0)
      return 0;
  return 1;
}

/* ---- the picture's open part (pbvr_screen_region) ----------------------- */

/* 1 when an open tile meets the pixel rectangle [x0, x1] x [y0, y1]. */
static int open_tile_in(const pbvr_screen_region* r, double x0, double x1, double y0, double y1)
{
  const int tiles_x = (r->width + r->tile - 1) / r->tile, tiles_y = (r->height + r->tile - 1) / r->tile;
  if (x1 < 0.0 || y1 < 0.0 || x0 >= r->width || y0 >= r->height)
    return 0;
  const int tx0 = x0 > 0.0 ? (int)(x0 / r->tile) : 0, ty0 = y0 > 0.0 ? (int)(y0 / r->tile) : 0;
  const int tx1 = x1 < r->width ? (int)(x1 / r->tile) : tiles_x - 1;
  const int ty1 = y1 < r->height ? (int)(y1 / r->tile) : tiles_y - 1;
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx)
      if (r->open_tiles[ty * tiles_x + tx])
        return 1;
  return 0;
}

int pbvr_region_points_elsewhere(const pbvr_screen_region* r, const double (*v)[3], int n)
{
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, w_min = INFINITY;
  for (int k = 0; k < n; ++k)
  {
    const double* m = r->mcdc;
    const double w = m[12] * v[k][0] + m[13] * v[k][1] + m[14] * v[k][2] + m[15];
    if (!(w > 0.0))
      return 0;
    const double x = (m[0] * v[k][0] + m[1] * v[k][1] + m[2] * v[k][2] + m[3]) / w;
    const double y = (m[4] * v[k][0] + m[5] * v[k][1] + m[6] * v[k][2] + m[7]) / w;
    x0 = fmin(x0, x), x1 = fmax(x1, x), y0 = fmin(y0, y), y1 = fmax(y1, y), w_min = fmin(w_min, w);
  }
  /* Clip to pixels, widened by half the largest side and a pixel. */
  const double hw = 0.5 * r->width, hh = 0.5 * r->height;
  const double reach = 0.5 * r->side_at_unit_w / w_min + 1.0;
  return !open_tile_in(r, (x0 + 1.0) * hw - reach, (x1 + 1.0) * hw + reach, (y0 + 1.0) * hh - reach,
    (y1 + 1.0) * hh + reach);
}

int pbvr_region_box_elsewhere(const pbvr_screen_region* r, const double box[6])
{
  double corners[8][3];
  for (int k = 0; k < 8; ++k)
  {
    corners[k][0] = box[(k & 1) ? 3 : 0];
    corners[k][1] = box[(k & 2) ? 4 : 1];
    corners[k][2] = box[(k & 4) ? 5 : 2];
  }
  return pbvr_region_points_elsewhere(r, (const double(*)[3])corners, 8);
}

/* What a camera needs of the sampling: the planes of its view, the size of
 * a pixel at each depth (pbvr_sizing.h), and whether particles sampled for
 * another view still serve this one.
 *
 * The view's four side planes bound what the image shows (the near and far
 * planes are left out: a perspective view's side planes already leave out
 * what is behind the eye). A pixel at depth z (along the view direction)
 * is 2 z tan(angle / 2) / height wide in perspective, 2 scale / height in a
 * parallel view.
 */
#ifndef PBVR_VIEW_H
#define PBVR_VIEW_H

#ifdef __cplusplus
extern "C" {
#endif

#include "pbvr_sizing.h"

typedef struct pbvr_camera
{
  double eye[3], focal[3], up[3];
  int parallel;          /* 1: a parallel projection */
  double view_angle;     /* perspective: the vertical view angle, degrees */
  double parallel_scale; /* parallel: half the view's height */
  double near_depth;     /* perspective: particles are sized for no nearer depth */
  int width, height;     /* the image, pixels */
} pbvr_camera;

/* The camera's four side planes (a, b, c, d; inside where a x + b y + c z
 * + d >= 0), the view widened by `margin` times its half width and half
 * height on each side. Returns 0 for a degenerate camera (eye at the focal
 * point, up along the view, no pixels). */
int pbvr_camera_planes(const pbvr_camera* camera, double margin, double planes[16]);

/* Tests against `count` planes (a, b, c, d; inside where a x + b y + c z
 * + d >= 0), as the sampler classifies cells: 1 when the four points all
 * lie outside one plane; when every point of the box (min x y z, max x y
 * z) lies outside one plane (its corner farthest along the normal does:
 * rounding is monotonic, so every point of its cells then does too); when
 * every point of the box lies inside every plane. */
int pbvr_planes_points_outside(const double* planes, int count, const double v[4][3]);
int pbvr_planes_box_outside(const double* planes, int count, const double box[6]);
int pbvr_planes_box_inside(const double* planes, int count, const double box[6]);

/* The camera's pixel sizes as a sizing (levels left to pbvr_sizing_fit). */
int pbvr_camera_sizing(const pbvr_camera* camera, pbvr_sizing* sizing);

/* A part of the picture, for passes drawn there alone (region by region):
 * the tiles of a width x height picture that are still open, and how the
 * mesh's points land on it. */
typedef struct pbvr_screen_region
{
  double mcdc[16];       /* model to clip coordinates, row-major, acting on columns */
  int width, height;     /* pixels */
  int tile;              /* pixels a side of a tile (the last column and row cut at the edge) */
  const unsigned char* open_tiles; /* ceil(width / tile) x ceil(height / tile) flags, rows from
                                      the bottom of the picture */
  double side_at_unit_w; /* the particles' largest side in pixels, times their w_clip */
} pbvr_screen_region;

/* 1 when no particle inside the hull of the n points (or inside the box)
 * can touch an open tile: the points (the box's corners) are projected,
 * their pixels' rectangle is widened by the largest particle side there
 * (at the nearest point's w_clip) plus a pixel, and no open tile meets it;
 * 0 when one does, or when a point lies at or behind the eye's plane. */
int pbvr_region_points_elsewhere(const pbvr_screen_region* r, const double (*v)[3], int n);
int pbvr_region_box_elsewhere(const pbvr_screen_region* r, const double box[6]);

/* How particles sampled for one view look in another. */
typedef struct pbvr_view_check
{
  int visible;        /* some of the box is in the view now */
  int entered;        /* some of the box in view now is outside the sampled planes */
  double side_max;    /* the largest and smallest particle side, in pixels now, */
  double side_min;    /* over the part of the box in view */
} pbvr_view_check;

/* Particles of the box (min x y z, max x y z) sampled with the table side l
 * and `sampled` (NULL: all of side l) inside `sampled_planes` (n of them;
 * 0: everywhere), seen by `now`: checked at the corners of the part of the
 * box in view and at the points of an 8 x 8 x 8 grid of the box in view. */
void pbvr_view_compare(const double box[6], double l, const pbvr_sizing* sampled,
  const double* sampled_planes, int n_sampled, const pbvr_camera* now, pbvr_view_check* out);

#ifdef __cplusplus
}
#endif

#endif

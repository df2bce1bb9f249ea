/* Particles sized for a camera: each cell gets its own particle side, so
 * that a particle covers about one pixel wherever the cell is.
 *
 * The table's side l is halved in area level by level, l_j = l 2^(-j/2),
 * and with it the density becomes ρ_j = 2^j ρ (ρ l² is kept, so the cell's
 * expected opacity, the paper's eq. 1, is the one of the table's side). A
 * cell's level j is the one whose side is nearest (in ratio) to the size of
 * a pixel at the cell's centroid,
 *   p = max(pixel, per_depth (centroid - eye) . dir),
 * clamped to [level_min, level_max]: j = round(2 log2(l / p)). A cell's
 * particles depend on its level alone, not on the range: 2^j is exact.
 * The sampler reads a sizing from pbvr_params (pbvr_sampler.h); a camera
 * makes one (pbvr_camera_sizing, pbvr_view.h).
 */
#ifndef PBVR_SIZING_H
#define PBVR_SIZING_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pbvr_sizing
{
  double eye[3], dir[3]; /* perspective: the camera's position, its unit view direction */
  double per_depth;      /* a pixel's size per unit of depth (2 tan(angle / 2) / height); 0: parallel */
  double pixel;          /* the size of a pixel: parallel, everywhere; perspective, the smallest */
  int level_min, level_max; /* at most 64 levels */
} pbvr_sizing;

/* The size of a pixel at x under `sizing`. */
double pbvr_sizing_pixel(const pbvr_sizing* sizing, const double x[3]);
/* The level of a cell with this centroid under `sizing`, for a table of side l. */
int pbvr_sizing_level(const pbvr_sizing* sizing, double l, const double centroid[3]);
/* The coarsest and finest levels of the box's corners (min x y z, max x y
 * z), clamped: every point of the box has a level between them (levels
 * fall with depth, which is linear). */
void pbvr_sizing_box_levels(
  const pbvr_sizing* sizing, double l, const double box[6], int* coarsest, int* finest);
/* Sets level_min and level_max to the levels of the points of the box
 * (min x y z, max x y z): every cell inside it then has its own level. Past
 * 64 levels the finest are dropped (the nearest cells get the finest kept). */
void pbvr_sizing_fit(pbvr_sizing* sizing, double l, const double box[6]);
/* Makes every cell's particles `levels` levels coarser (2^(levels/2) times
 * the side): as for pixels that much larger, the level range moved along. */
void pbvr_sizing_coarsen(pbvr_sizing* sizing, int levels);

#ifdef __cplusplus
}
#endif

#endif

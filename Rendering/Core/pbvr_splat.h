/* Ensemble averaging of PBVR particles on the CPU: the picture that the
 * particle mapper's OpenGL passes make, without OpenGL.
 *
 * The particles come sorted by ensemble pass (offsets[r] .. offsets[r + 1]
 * is pass r of R). For every pass r < passes, each particle is projected by
 * MCDC (clip coordinates), dropped when its centre is outside the clip
 * volume (as OpenGL drops a point), and drawn as an opaque square of
 * n x n pixels, where its projected side s = side_at_unit_w / w_clip is
 * rounded to n = floor(s) or floor(s) + 1 at random with
 *
 *   P(n = floor(s) + 1) = (s² - floor(s)²) / (2 floor(s) + 1),
 *
 * so that E[n²] = s². The random number is a hash of the bits of the
 * particle's position and of the seed: the same hash as the mapper's vertex
 * shader, so both paths round each particle the same way. A square covers
 * the pixels whose centres lie in [x_w - n/2, x_w + n/2) with x_w snapped to
 * 1/256 of a pixel, from column ceil(x_w - n/2 - 1/2), the same for rows:
 * Mesa's rule (llvmpipe's, and 8 bits of sub-pixel precision as GPUs
 * have); OpenGL's rule for points, floor(x_w - n/2 + 1/2), differs from it
 * only within 1/512 of a tie. Within a pass the nearest particle wins
 * (depth test LESS against the pass's own depth, cleared to 1: a depth of 1
 * is not kept; on a tie the first drawn stays), and no particle is kept
 * where it is not nearer than the scene's depth.
 *
 * Colour: the scalar through the lookup table (linear between the entries'
 * middles, clamped to the end entries, log10 of the scalar with lut_log), or
 * the particle's RGB bytes, or white; with normals and shading on, times
 * clamp(ambient + diffuse |N·L|, 0, 1), L the headlight (towards the eye).
 *
 * The passes are summed with the number of passes that hit each pixel. The
 * sums are exact integers (16-bit colours a pass, 32-bit window depths a
 * pass), so the order in which threads add the passes does not matter: the
 * frame is bit for bit the same for any number of threads. OpenMP threads
 * take whole passes, each with its own pass image (with fewer passes than
 * threads, each pass is shared out and the threads' images are merged by
 * depth and drawing order); a pass pixel keeps the
 * depth and the drawing order of the particle that won it, and the colour
 * is computed once per pixel a pass keeps; only the pixels a pass touched
 * are added and cleared, so a pass costs its particles, not the image.
 *
 * Output, w x h row-major from the bottom row as OpenGL stores images:
 *   sum[4 p .. 4 p + 3] = (Σ_r r_r, Σ_r g_r, Σ_r b_r, hits)
 *   depth_sum[p]        = Σ_r depth_r over the passes that hit p.
 * which is what the mapper's GPU passes leave in their sum textures.
 */
#ifndef PBVR_SPLAT_H
#define PBVR_SPLAT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One set of particles (the mapper's block). */
typedef struct pbvr_splat_block
{
  const float* xyz;            /* 3 floats a particle, in pass order */
  const float* scalar;         /* 1 float a particle through the lut, or NULL */
  const unsigned char* rgb;    /* colour bytes (rgb_components a particle), or NULL */
  int rgb_components;          /* 3 or 4 */
  const float* normal;         /* 3 floats a particle, or NULL (no shading) */
  const int64_t* offsets;      /* R + 1 pass offsets */
  int R;                       /* passes in offsets */
  float side_at_unit_w;        /* projected side in pixels times w_clip */
} pbvr_splat_block;

/* The view and the shading. Matrices are row-major, acting on columns. */
typedef struct pbvr_splat_view
{
  int width, height;
  double mcdc[16];             /* model to clip coordinates */
  double mcvc[16];             /* model to view (eye) coordinates */
  double normal_matrix[9];     /* model normals to view coordinates */
  int parallel;                /* parallel projection: L = (0, 0, 1) */
  int seed;
  int shading;                 /* Lambert with the normals (where there are normals) */
  float ambient, diffuse;
  int max_side;                /* the largest square side (OpenGL's point size range) */
  const float* scene_depth;    /* w x h window depths in [0, 1], or NULL */
  const unsigned char* open;   /* w x h: 0 where no pass keeps a particle (the parts of a
                                  picture already finished, pbvr_splat_open_tiles), or NULL */
  const unsigned char* lut;    /* lut_size RGBA entries, or NULL */
  int lut_size;
  double lut_range[2];         /* log10 of the table's range with lut_log */
  int lut_log;
} pbvr_splat_view;

/* The threads' pass images and sums, kept from one frame to the next (a
 * frame then touches no new memory). */
typedef struct pbvr_splat_workspace pbvr_splat_workspace;
pbvr_splat_workspace* pbvr_splat_workspace_new(void);
void pbvr_splat_workspace_free(pbvr_splat_workspace* ws);

/* Draws passes 0 .. passes - 1 (at most each block's R) of every block with
 * `threads` OpenMP threads (<= 0: OpenMP's default; fewer where their
 * images, 36 bytes a pixel each, would take more than 1 GiB together or
 * memory runs out) into sum (4 w h floats)
 * and depth_sum (w h floats), with the images of ws (NULL: made and freed
 * in the call). *particles, when not NULL, receives the number of particles
 * of the passes drawn. A pass holds fewer than 2^32 particles. Returns 0,
 * or -1 when memory ran out (sum and depth_sum are then zero). */
int pbvr_splat(pbvr_splat_workspace* ws, const pbvr_splat_view* view,
  const pbvr_splat_block* blocks, int nblocks, int passes, int threads, float* sum,
  float* depth_sum, int64_t* particles);

/* The exact sums of a frame, which a caller keeps to add passes to it in
 * several calls (progressive passes): PBVR_SPLAT_EXACT integers a pixel,
 *   Σ r, Σ g, Σ b (16-bit units), hits, Σ depth (2^-32 units),
 *   Σ (r + g + b)² (16-bit units squared: the passes' spread),
 * in any order the same integers, so a frame drawn in several calls is bit
 * for bit the frame of one. */
#define PBVR_SPLAT_EXACT 6

/* Draws passes first .. first + count - 1 (at most each block's R) as
 * pbvr_splat does and adds them to `exact` (w h PBVR_SPLAT_EXACT, the
 * caller zeroes it for a new frame). Returns 0, or -1 when memory ran out
 * (exact unchanged). */
int pbvr_splat_accumulate(pbvr_splat_workspace* ws, const pbvr_splat_view* view,
  const pbvr_splat_block* blocks, int nblocks, int first, int count, int threads, uint64_t* exact,
  int64_t* particles);

/* The exact sums as pbvr_splat writes its float ones. */
void pbvr_splat_exact_to_float(const uint64_t* exact, size_t pixels, float* sum, float* depth_sum);

/* The standard error of the mean of R passes at one pixel of exact sums
 * e, in 8-bit levels of grey ((r + g + b) / 3): the passes' sample
 * standard deviation over sqrt(R), each pass's value the colour of the
 * particle it kept there or, where it kept none, the scene behind
 * (scene_grey, its (r + g + b) / 3 in [0, 1]). 0 for R < 2 or no hit. */
double pbvr_splat_pixel_error(const uint64_t* e, float scene_grey, int R);

/* The noise left in a frame of R passes: the `percentile` (0 .. 1) of the
 * covered pixels' (at least one hit) standard errors, in 8-bit levels;
 * scene_grey w h greys of the scene behind (NULL: black); passes_at each
 * pixel's passes where parts of the frame stopped sooner (NULL: R at every
 * pixel). *covered: how many pixels were covered. -1 for R < 2 or when
 * memory ran out. */
double pbvr_splat_noise(const uint64_t* exact, const float* scene_grey, const int32_t* passes_at,
  size_t pixels, int R, double percentile, size_t* covered);

/* The covered pixels' standard errors (pbvr_splat_pixel_error) into
 * errors (room for `pixels`), those where shown[q] is not 0 (shown NULL:
 * all), with each pixel's passes (passes_at as above); returns how many. */
size_t pbvr_splat_pixel_errors(const uint64_t* exact, const float* scene_grey,
  const int32_t* passes_at, const unsigned char* shown, size_t pixels, int R, double* errors);

/* Region by region: a frame of w x h pixels in tiles of tile x tile (the
 * last column and row of tiles cut at its edge), tiles_x = ceil(w / tile)
 * by tiles_y. pbvr_splat_noisy_tiles marks (noisy[t] = 1) each tile holding
 * a pixel, shown (shown NULL: every pixel) and covered, whose standard
 * error after its passes (passes_at as above) is above `target`; it leaves
 * the other flags as they are, so that several ranks' marks can be
 * joined. pbvr_splat_open_tiles then opens exactly the tiles with a noisy
 * tile in the 3 x 3 tiles around them (a tile's particles reach past it,
 * and a pixel not covered yet may be) and sets open (w h pixel flags) from
 * them. Returns the tiles open. */
void pbvr_splat_noisy_tiles(const uint64_t* exact, const float* scene_grey,
  const int32_t* passes_at, const unsigned char* shown, int w, int h, int tile, int R,
  double target, unsigned char* noisy);
size_t pbvr_splat_open_tiles(
  const unsigned char* noisy, int w, int h, int tile, unsigned char* open_tiles, unsigned char* open);

/* The `percentile` (0 .. 1) of n values, sorting them: the ceil(p n)-th
 * smallest (the smallest for p = 0); 0 for n = 0. */
double pbvr_splat_percentile(double* values, size_t n, double percentile);

/* One pixel that one pass kept: what a rank sends of its pass images to
 * the rank that composites that pixel (16 bytes). */
typedef struct pbvr_splat_hit
{
  uint32_t pixel;              /* y w + x */
  uint32_t depth;              /* the window depth's float bits (< 1) */
  uint16_t rgb[3];             /* the colour, 16-bit (65535 is 1) */
  uint16_t pass;               /* the pass */
} pbvr_splat_hit;

/* Draws passes first .. first + count - 1 (at most each block's R) as
 * pbvr_splat does, and instead of summing them returns every pixel each
 * pass kept: *hits (malloc'ed, the caller frees; NULL when none), *nhits of
 * them, pass after pass in pass order. pbvr_splat's sums are these hits
 * added up (pbvr_composite.h adds several ranks' hits). The image holds
 * fewer than 2^32 pixels and first + count <= 65536. Returns 0, or -1 when
 * memory ran out (nothing returned). */
int pbvr_splat_hits(pbvr_splat_workspace* ws, const pbvr_splat_view* view,
  const pbvr_splat_block* blocks, int nblocks, int first, int count, int threads,
  pbvr_splat_hit** hits, int64_t* nhits, int64_t* particles);

/* A depth's float bits in the exact units pbvr_splat sums (depth · 2^32). */
uint64_t pbvr_splat_depth_units(uint32_t depth_bits);

/* Exact sums (Σ r, Σ g, Σ b in 16-bit units, hits, Σ depth in 2^-32) as
 * pbvr_splat writes them: sum4 (4 floats) and *depth. */
void pbvr_splat_to_float(const uint64_t s[5], float* sum4, float* depth);

/* The hash of the rounding: a uniform number in [0, 1) from a position's
 * bits and the seed (the vertex shader's uniformHash). */
float pbvr_splat_uniform(const float xyz[3], int seed);

#ifdef __cplusplus
}
#endif

#endif

/* What the files of the CPU splatter share (private to Rendering/Core):
 * the view and the table in float, a thread's pass image and its share of
 * the sums, a batch of projected particles, and the fixed-point units the
 * passes are summed in. The files, one idea each:
 *
 *   pbvr_splat_project.c  projection, stochastic rounding of the side (the
 *                         position hash), Mesa's pixel coverage
 *   pbvr_splat_depth.c    the pass images and the depth test (a pass drawn
 *                         into its keys; threads' shares merged by key)
 *   pbvr_splat_shade.h    a kept particle's colour (table, bytes, Lambert)
 *   pbvr_splat_sums.c     a pass's kept pixels shaded and summed, or
 *                         returned as hits; the threads' sums into floats
 *   pbvr_splat.c          the calls: workspace, threads, the passes shared
 *                         out among them */
#ifndef PBVR_SPLAT_INTERNAL_H
#define PBVR_SPLAT_INTERNAL_H

#include "pbvr_splat.h"

#include <stddef.h>
#include <stdint.h>
#include <string.h>

static inline uint32_t pbvr_float_bits(float x)
{
  uint32_t b;
  memcpy(&b, &x, sizeof b);
  return b;
}

/* A pass's colours are 16-bit fixed point, three in a word. */
#define COLOR_ONE 65535.0f
/* A pass's depths are 32-bit fixed point: depth · 2^32, depth < 1. */
#define DEPTH_ONE 4294967296.0

/* What one thread draws a pass into, and its share of the sums. A pass
 * pixel holds one 64-bit key: the window depth's bits (a positive float's
 * bits order as the float does) above the particle's ordinal in the pass
 * (its place in drawing order), so one comparison is OpenGL's depth test
 * LESS with its tie rule (the first drawn stays), and the colour is
 * computed only for the particles that are left at the end of the pass. */
struct sums
{
  uint32_t rgb[3];   /* Σ colour, 16-bit units */
  uint32_t hits;     /* passes that hit */
  uint64_t depth;    /* Σ depth, 32-bit units */
  uint64_t grey2;    /* Σ (r + g + b)², 16-bit units */
};

typedef struct pass_image
{
  uint64_t* key;     /* CLEARED where the pass drew nothing */
  int32_t* touched;  /* the pixels this pass drew, in the order first drawn */
  struct sums* sum;  /* the passes this thread drew, summed */
} pass_image;

/* Depth 1 and ordinal 0: below it are exactly the keys of depths < 1, as
 * OpenGL's LESS against a depth cleared to 1 keeps them. */
#define CLEARED ((uint64_t)0x3F800000u << 32)

/* The view in float, as the shader computes it, and the table in float. */
typedef struct frame
{
  float m[16], v[16], nm[9];
  float half_w, half_h;
  int w, h, max_side;
  uint32_t seed_mix;
  int parallel, shading;
  float ambient, diffuse;
  const float* scene;
  const unsigned char* open;
  const float* lut;  /* 3 floats an entry */
  int lut_size;
  float lut_lo, lut_scale;
  int lut_log;
} frame;

/* Particles first .. first + m - 1 (m <= BATCH) of a block, projected: the
 * square's side n (0: not drawn: outside the clip volume or rounded to
 * nothing), the pixels its square covers within the image, its window
 * depth. Batches keep the projection's arithmetic apart from the scattered
 * writes. */
#define BATCH 64
typedef struct batch
{
  int n[BATCH];
  int x0[BATCH], y0[BATCH], x1[BATCH], y1[BATCH]; /* the square within the image */
  float z[BATCH];
} batch;

/* pbvr_splat_project.c */
void pbvr_splat_project(const frame* f, const pbvr_splat_block* b, int64_t first, int m,
  batch* restrict out);

/* pbvr_splat_depth.c */
int pbvr_splat_alloc_image(pass_image* im, size_t pixels);
void pbvr_splat_free_image(pass_image* im);
int64_t pbvr_splat_draw(const frame* f, const pbvr_splat_block* b, int64_t first, int64_t last,
  uint32_t ordinal, pass_image* im, int64_t touched);
void pbvr_splat_merge(pass_image* images, int T, int64_t* share);

/* pbvr_splat_sums.c: where a pass goes. With hits, pass r's kept pixels go
 * to a new array hits[r - first] (counts[r - first] of them; NULL and 0
 * when it kept none or memory ran out, then failed is set). */
typedef struct sink
{
  int first;
  pbvr_splat_hit** hits;
  int64_t* counts;
  int failed;
} sink;
void pbvr_splat_finish_pass(const frame* f, const pbvr_splat_block* blocks, int nblocks, int r,
  pass_image* im, int64_t touched, sink* out);
void pbvr_splat_collect(pass_image* images, int T, size_t pixels, float* sum, float* depth_sum);
void pbvr_splat_collect_exact(pass_image* images, int T, size_t pixels, uint64_t* exact);

#endif

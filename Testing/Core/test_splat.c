/* The CPU splatting core (pbvr_splat.h). The views are identity-like
 * (MCDC = identity: clip = model coordinates, w = 1), so a particle at model
 * (x, y, z) lands at window x_w = (x + 1) w / 2, y_w = (y + 1) h / 2 and
 * depth (z + 1) / 2, and its side is side_at_unit_w pixels; positions are
 * chosen dyadic so these are exact in float.
 *
 * - footprint: squares of 1 to 4 pixels at 1,024 sub-pixel offsets in each
 *   axis cover exactly the n x n block from ceil(c - n/2 - 1/2), c snapped
 *   to 1/256 (ties to even); that is floor(c - n/2 + 1/2) except where
 *   c - n/2 + 1/2 is within 1/512 of an integer; the colour is the 16-bit
 *   value of the bytes, hits 1, the depth exact, every other pixel 0;
 * - stochastic rounding: sides 0.6, 1.5 and 2.5 on 16,384 separate cells
 *   of a 768 x 768 image, 4 seeds: every particle's square has the side
 *   floor(s) + (pbvr_splat_uniform(xyz, seed) < (s² - f²) / (2 f + 1))
 *   (all 65,536 squares, pixel for pixel); the mean area is s² within 5
 *   binomial standard errors (sqrt(Var[n²] / N)); the hash passes KS at
 *   significance 0.001;
 * - the depth test within a pass (nearer wins in either order, a tie keeps
 *   the first drawn, across blocks and in a later pass too, per pixel for
 *   overlapping squares) and the sum across passes;
 * - the scene depth (kept where depth < scene, not where equal or beyond;
 *   a scene all at 1 changes nothing);
 * - clipping: centres outside the clip volume (x, y, z beyond ±w, w = 0,
 *   w < 0) draw nothing even where the square would reach the image;
 *   squares at the border are cut to the image (ASan checks the writes);
 *   max_side caps the side;
 * - determinism: 70,000 particles in two blocks (LUT colours; RGBA bytes
 *   with normals and shading under a perspective view), with and without a
 *   scene depth, give the same bytes for 1, 2, 3 and the default number of
 *   threads, with a workspace reused (also across image sizes) and without,
 *   and for 1 and 2 passes on 2, 3 and 5 threads (each pass shared out);
 *   and they match a naive reference (one pass after another, the winner
 *   of each pixel by strict <, colours in double): hits exactly, colours
 *   within hits · 2/65535 (the 16-bit rounding, 0.5/65535, plus the float
 *   LUT coordinate, u = 256 t - 1/2 rounded to ulp(256)/2 = 2^-16, times an
 *   entry difference <= 1), depths within hits · 2^-32 (the 32-bit fixed
 *   point) plus the float rounding of the sum (2^-24 relative);
 * - accumulation: 144 passes of one particle each sum to exactly
 *   Σ 16-bit colour / 65535 and 144 hits, for 1, 3 and the default threads;
 * - the lookup table: middles of entries, halfway between them (entries
 *   chosen with even sums, so the mean is an exact 16-bit value), clamping
 *   at both ends, log10 with lut_log (within 1/65535: log10f is not
 *   exact), one entry, the precedence LUT > RGB > white, 4-byte colours;
 * - shading: ambient + diffuse |N·L| for the headlight (parallel: L =
 *   (0, 0, 1); perspective: towards the eye through MCVC), clamped to
 *   [0, 1], normals through the normal matrix and normalised, shading off
 *   or no normals: the plain colour; within 1/65535 (16-bit rounding of a
 *   float product);
 * - the particles count (the passes drawn, clipped particles included),
 *   passes capped at the smallest block's R, passes <= 0 draw nothing.
 * - the far plane: a particle at depth exactly 1 is not kept (LESS against
 *   a pass cleared to 1), with or without a scene depth.
 */
#include "pbvr_splat.h"
#include "pbvr_test.h"
#include "pbvr_test_splat.h"

#include <math.h>
#include <string.h>

/* ---------------------------------------------------------------- helpers */

typedef struct img
{
  int w, h;
  float* sum;
  float* depth;
  int64_t particles;
} img;

static img img_new(int w, int h)
{
  img m = { w, h, malloc(4 * (size_t)w * h * sizeof(float)), malloc((size_t)w * h * sizeof(float)),
    -1 };
  if (!m.sum || !m.depth)
  {
    fprintf(stderr, "out of memory\n");
    exit(2);
  }
  return m;
}

static void img_free(img* m)
{
  free(m->sum);
  free(m->depth);
}

/* The call must overwrite every value: fill with garbage first. */
static int render(img* m, const pbvr_splat_view* v, const pbvr_splat_block* b, int nb, int passes,
  int threads, pbvr_splat_workspace* ws)
{
  memset(m->sum, 0x7F, 4 * (size_t)m->w * m->h * sizeof(float));
  memset(m->depth, 0x7F, (size_t)m->w * m->h * sizeof(float));
  m->particles = -1;
  const int rc = pbvr_splat(ws, v, b, nb, passes, threads, m->sum, m->depth, &m->particles);
  CHECK_INT(rc, 0);
  return rc;
}

static void view_init(pbvr_splat_view* v, int w, int h)
{
  pbvr_test_identity_view(v, w, h, 1);
  v->ambient = 0.25f;
  v->diffuse = 0.5f;
}

/* The model point at window (xw, yw) and window depth d (identity MCDC). */
static void at(float xyz[3], double xw, double yw, double d, int w, int h)
{
  xyz[0] = (float)(2.0 * xw / w - 1.0);
  xyz[1] = (float)(2.0 * yw / h - 1.0);
  xyz[2] = (float)(2.0 * d - 1.0);
}

/* The first pixel of a square of n pixels centred at c: c snapped to
 * 1/256 (ties to even), then ceil(c - n/2 - 1/2). */
static int first_pixel(double c, int n)
{
  return (int)ceil(nearbyint(c * 256.0) / 256.0 - 0.5 * n - 0.5);
}

/* The expected frame as the exact integers the header describes: per pixel
 * Σ 16-bit colours, hits, Σ depths in units of 2^-32. */
typedef struct expect
{
  int w, h;
  uint64_t* c; /* 5 a pixel */
} expect;

static expect expect_new(int w, int h)
{
  expect e = { w, h, calloc(5 * (size_t)w * h, sizeof(uint64_t)) };
  if (!e.c)
    exit(2);
  return e;
}

static void expect_clear(expect* e)
{
  memset(e->c, 0, 5 * (size_t)e->w * e->h * sizeof(uint64_t));
}

/* One pass's pixel: colour as bytes (16-bit value byte · 257), depth a
 * multiple of 2^-32. */
static void expect_add(expect* e, int x, int y, const unsigned char rgb[3], double depth)
{
  if (x < 0 || y < 0 || x >= e->w || y >= e->h)
    return;
  uint64_t* c = e->c + 5 * ((size_t)y * e->w + x);
  for (int j = 0; j < 3; j++)
    c[j] += (uint64_t)rgb[j] * 257u;
  c[3] += 1;
  c[4] += (uint64_t)ldexp(depth, 32);
}

static void expect_set(expect* e, int x, int y, const unsigned char rgb[3], double depth)
{
  memset(e->c + 5 * ((size_t)y * e->w + x), 0, 5 * sizeof(uint64_t));
  expect_add(e, x, y, rgb, depth);
}

/* A square of side n centred at window (xw, yw), clipped to the image. */
static void expect_square(expect* e, double xw, double yw, int n, const unsigned char rgb[3],
  double depth)
{
  const int x0 = first_pixel(xw, n), y0 = first_pixel(yw, n);
  for (int y = y0; y < y0 + n; y++)
    for (int x = x0; x < x0 + n; x++)
      expect_add(e, x, y, rgb, depth);
}

/* Exact comparison; reports the first differing pixel; returns the count. */
static int compare_at(const img* m, const expect* e, const char* what, int line)
{
  int bad = 0;
  for (int q = 0; q < m->w * m->h; q++)
  {
    const uint64_t* c = e->c + 5 * (size_t)q;
    const float want[5] = { (float)((double)c[0] / 65535.0), (float)((double)c[1] / 65535.0),
      (float)((double)c[2] / 65535.0), (float)c[3], (float)ldexp((double)c[4], -32) };
    const float got[5] = { m->sum[4 * q], m->sum[4 * q + 1], m->sum[4 * q + 2], m->sum[4 * q + 3],
      m->depth[q] };
    if (memcmp(want, got, sizeof want) != 0)
    {
      if (bad == 0)
        CHECK_MSG(0, "%s (line %d): pixel (%d, %d): got (%.9g %.9g %.9g | %g hits | %.9g), "
                     "expected (%.9g %.9g %.9g | %g | %.9g)",
          what, line, q % m->w, q / m->w, got[0], got[1], got[2], got[3], got[4], want[0], want[1],
          want[2], want[3], want[4]);
      bad++;
    }
  }
  return bad;
}
#define COMPARE(m, e, what) compare_at((m), (e), (what), __LINE__)

static int is_zero(const img* m)
{
  for (int q = 0; q < m->w * m->h; q++)
    if (m->sum[4 * q] != 0.0f || m->sum[4 * q + 1] != 0.0f || m->sum[4 * q + 2] != 0.0f ||
      m->sum[4 * q + 3] != 0.0f || m->depth[q] != 0.0f)
      return 0;
  return 1;
}

/* The number of pixels hit; *where receives the last one. */
static int hit_pixels(const img* m, int* where)
{
  int count = 0;
  for (int q = 0; q < m->w * m->h; q++)
    if (m->sum[4 * q + 3] != 0.0f)
    {
      count++;
      *where = q;
    }
  return count;
}

static const unsigned char RED[3] = { 250, 10, 20 }, GREEN[3] = { 30, 240, 60 },
                           BLUE[3] = { 0, 0, 255 }, WHITE[3] = { 255, 255, 255 };

/* ---------------------------------------------------------- 1. footprint */

static void test_footprint(pbvr_splat_workspace* ws)
{
  enum { W = 32, H = 16 };
  pbvr_splat_view v;
  view_init(&v, W, H);
  img m = img_new(W, H);
  expect e = expect_new(W, H);
  const unsigned char rgb[3] = { 255, 128, 0 };
  const int64_t off[2] = { 0, 1 };
  int bad = 0, differs = 0, near_ties = 0, windows = 0;
  for (int n = 1; n <= 4; n++)
    for (int k = 0; k < 1024; k++)
    {
      const double cx = 12.0 + k / 1024.0, cy = 6.0 + ((k * 389) % 1024) / 1024.0;
      float xyz[3];
      at(xyz, cx, cy, 0.25, W, H);
      windows += (xyz[0] + 1.0f) * 16.0f == (float)cx && (xyz[1] + 1.0f) * 8.0f == (float)cy &&
        (xyz[2] * 0.5f + 0.5f) == 0.25f;
      pbvr_splat_block b = { .xyz = xyz, .rgb = rgb, .rgb_components = 3, .offsets = off, .R = 1,
        .side_at_unit_w = (float)n };
      render(&m, &v, &b, 1, 1, 1, ws);
      CHECK_INT(m.particles, 1);
      expect_clear(&e);
      expect_square(&e, cx, cy, n, rgb, 0.25);
      bad += COMPARE(&m, &e, "footprint") != 0;
      /* Against OpenGL's floor(c - n/2 + 1/2) (the header's rule): equal
       * except within 1/512 of a tie, where the 1/256 snap decides. */
      const double c2[2] = { cx, cy };
      for (int a = 0; a < 2; a++)
      {
        const double t = c2[a] - 0.5 * n + 0.5;
        const int gl = (int)floor(t), first = first_pixel(c2[a], n);
        const int near_tie = fabs(t - nearbyint(t)) <= 1.0 / 512.0;
        differs += gl != first;
        near_ties += near_tie;
        CHECK_MSG(gl == first || near_tie, "c %.10g n %d: ceil rule %d, floor rule %d", c2[a], n,
          first, gl);
      }
    }
  CHECK_INT(windows, 4 * 1024);
  CHECK_INT(bad, 0);
  CHECK(differs > 0 && differs <= near_ties);
  /* The colour itself: the bytes / 255 to 16 bits (0.5/65535). */
  {
    float xyz[3];
    at(xyz, 12.5, 6.5, 0.25, W, H);
    pbvr_splat_block b = { .xyz = xyz, .rgb = rgb, .rgb_components = 3, .offsets = off, .R = 1,
      .side_at_unit_w = 1.0f };
    render(&m, &v, &b, 1, 1, 1, ws);
    const int q = 6 * W + 12;
    CHECK_NEAR(m.sum[4 * q], 1.0, 0.5 / 65535);
    CHECK_NEAR(m.sum[4 * q + 1], 128.0 / 255.0, 0.5 / 65535);
    CHECK_DBL(m.sum[4 * q + 2], 0.0);
    CHECK_DBL(m.sum[4 * q + 3], 1.0);
    CHECK_NEAR(m.depth[q], 0.25, 0x1p-24);
    int where = -1;
    CHECK_INT(hit_pixels(&m, &where), 1);
  }
  img_free(&m);
  free(e.c);
}

/* ------------------------------------------------ 2. stochastic rounding */

static void test_rounding(void)
{
  enum { CELLS = 128, CELL = 6, W = CELLS * CELL, N = CELLS * CELLS, FRAMES = 4 };
  const float sides[3] = { 0.6f, 1.5f, 2.5f };
  float* xyz = malloc(3 * sizeof(float) * N);
  double* u = malloc(sizeof(double) * N * FRAMES);
  unsigned char* want = malloc((size_t)W * W);
  img m = img_new(W, W);
  pbvr_splat_view v;
  view_init(&v, W, W);
  const int64_t off[2] = { 0, N };
  for (int si = 0; si < 3; si++)
  {
    const float s = sides[si];
    const float f = floorf(s);
    const float p = (s * s - f * f) / (2.0f * f + 1.0f);
    test_rng rng = { 4242u + (uint64_t)si };
    double area = 0.0;
    int bad_pixels = 0, overlaps = 0, outside = 0;
    for (int fr = 0; fr < FRAMES; fr++)
    {
      v.seed = 17 + fr;
      memset(want, 0, (size_t)W * W);
      for (int i = 0; i < N; i++)
      {
        const double cx = CELL * (i % CELLS) + 3 + test_range(&rng, -0.9, 0.9);
        const double cy = CELL * (i / CELLS) + 3 + test_range(&rng, -0.9, 0.9);
        float* q = xyz + 3 * i;
        q[0] = (float)(cx / (W / 2) - 1.0);
        q[1] = (float)(cy / (W / 2) - 1.0);
        q[2] = (float)test_range(&rng, -0.9, 0.9);
        const float ui = pbvr_splat_uniform(q, v.seed);
        outside += !(ui >= 0.0f && ui < 1.0f);
        u[fr * N + i] = ui;
        const int n = (int)f + (ui < p);
        area += (double)n * n;
        /* The window coordinates in float, as the identity view gives them. */
        const double wx = (q[0] + 1.0f) * (float)(W / 2), wy = (q[1] + 1.0f) * (float)(W / 2);
        const int x0 = first_pixel(wx, n), y0 = first_pixel(wy, n);
        for (int y = y0; y < y0 + n; y++)
          for (int x = x0; x < x0 + n; x++)
          {
            overlaps += want[y * W + x] != 0;
            want[y * W + x] = 1;
          }
      }
      pbvr_splat_block b = { .xyz = xyz, .offsets = off, .R = 1, .side_at_unit_w = s };
      render(&m, &v, &b, 1, 1, 2, NULL);
      CHECK_INT(m.particles, N);
      for (int q = 0; q < W * W; q++)
        bad_pixels += m.sum[4 * q + 3] != (float)want[q] ||
          m.sum[4 * q] != (want[q] ? 1.0f : 0.0f);
    }
    CHECK_INT(outside, 0);
    CHECK_INT(overlaps, 0);
    CHECK_MSG(bad_pixels == 0, "side %g: %d pixels differ from the hash's rounding", s, bad_pixels);
    /* E[n²] = s²; Var[n²] = (1 - P) f⁴ + P (f + 1)⁴ - s⁴. */
    const double P = ((double)s * s - (double)f * f) / (2.0 * f + 1.0);
    const double var = (1.0 - P) * pow(f, 4) + P * pow(f + 1.0, 4) - pow(s, 4);
    const double se = sqrt(var / (N * FRAMES));
    CHECK_NEAR(area / (N * FRAMES), (double)s * s, 5.0 * se);
    const double d = test_ks(u, (size_t)N * FRAMES, NULL);
    CHECK_MSG(d * sqrt((double)N * FRAMES) < PBVR_KS_CRIT_0001, "hash KS sqrt(n) D = %g",
      d * sqrt((double)N * FRAMES));
  }
  /* The hash depends on the position's bits and the seed. */
  {
    const float a[3] = { 0.25f, -0.5f, 0.125f };
    const float b[3] = { 0.25f, -0.5f, nextafterf(0.125f, 1.0f) };
    CHECK(pbvr_splat_uniform(a, 1) == pbvr_splat_uniform(a, 1));
    CHECK(pbvr_splat_uniform(a, 1) != pbvr_splat_uniform(a, 2));
    CHECK(pbvr_splat_uniform(a, 1) != pbvr_splat_uniform(b, 1));
  }
  img_free(&m);
  free(want);
  free(u);
  free(xyz);
}

/* ---------------------------------------------------------- 3. depth test */

/* m particles in one block, one pass (or R passes by off). */
static void run(img* m, const pbvr_splat_view* v, const float* xyz, const unsigned char* rgb,
  const int64_t* off, int R, float side)
{
  pbvr_splat_block b = { .xyz = xyz, .rgb = rgb, .rgb_components = 3, .offsets = off, .R = R,
    .side_at_unit_w = side };
  render(m, v, &b, 1, R, 1, NULL);
}

static void test_depth(void)
{
  enum { W = 16, H = 16 };
  pbvr_splat_view v;
  view_init(&v, W, H);
  img m = img_new(W, H);
  expect e = expect_new(W, H);
  const double X = 5.5, Y = 9.5;
  for (int n = 1; n <= 2; n++)
  {
    float xyz[6];
    unsigned char rgb[6];
    const int64_t off[2] = { 0, 2 };
    /* The nearer wins, in either order. */
    for (int order = 0; order < 2; order++)
    {
      at(xyz + 3 * order, X, Y, 0.25, W, H);
      at(xyz + 3 * (1 - order), X, Y, 0.75, W, H);
      memcpy(rgb + 3 * order, RED, 3);
      memcpy(rgb + 3 * (1 - order), GREEN, 3);
      run(&m, &v, xyz, rgb, off, 1, (float)n);
      expect_clear(&e);
      expect_square(&e, X, Y, n, RED, 0.25);
      CHECK_INT(COMPARE(&m, &e, order ? "nearer second" : "nearer first"), 0);
      CHECK_INT(m.particles, 2);
    }
    /* Equal depths, the same position: the first drawn stays. */
    for (int order = 0; order < 2; order++)
    {
      at(xyz, X, Y, 0.5, W, H);
      at(xyz + 3, X, Y, 0.5, W, H);
      memcpy(rgb, order ? GREEN : RED, 3);
      memcpy(rgb + 3, order ? RED : GREEN, 3);
      run(&m, &v, xyz, rgb, off, 1, (float)n);
      expect_clear(&e);
      expect_square(&e, X, Y, n, order ? GREEN : RED, 0.5);
      CHECK_INT(COMPARE(&m, &e, "tie"), 0);
    }
    /* Equal depths, other positions over the same pixels. */
    at(xyz, X, Y, 0.5, W, H);
    at(xyz + 3, X - 0.25, Y - 0.125, 0.5, W, H);
    memcpy(rgb, BLUE, 3);
    memcpy(rgb + 3, RED, 3);
    run(&m, &v, xyz, rgb, off, 1, (float)n);
    /* The second square covers the same pixels as the first. */
    CHECK_INT(first_pixel(X, n), first_pixel(X - 0.25, n));
    CHECK_INT(first_pixel(Y, n), first_pixel(Y - 0.125, n));
    expect_clear(&e);
    expect_square(&e, X, Y, n, BLUE, 0.5);
    CHECK_INT(COMPARE(&m, &e, "tie, other positions"), 0);
    /* A tie in a later pass: the ordinal counts from the pass's start. */
    {
      float x3[9];
      unsigned char c3[9];
      const int64_t off2[3] = { 0, 1, 3 };
      at(x3, 1.5, 1.5, 0.5, W, H);
      at(x3 + 3, X, Y, 0.5, W, H);
      at(x3 + 6, X, Y, 0.5, W, H);
      memcpy(c3, WHITE, 3);
      memcpy(c3 + 3, GREEN, 3);
      memcpy(c3 + 6, RED, 3);
      run(&m, &v, x3, c3, off2, 2, (float)n);
      expect_clear(&e);
      expect_square(&e, 1.5, 1.5, n, WHITE, 0.5);
      expect_square(&e, X, Y, n, GREEN, 0.5);
      CHECK_INT(COMPARE(&m, &e, "tie in pass 1"), 0);
      CHECK_INT(m.particles, 3);
    }
    /* Across blocks: block 0 is drawn first. */
    {
      float a[3], b3[3];
      const int64_t o1[2] = { 0, 1 };
      at(a, X, Y, 0.5, W, H);
      at(b3, X, Y, 0.5, W, H);
      pbvr_splat_block bl[2] = {
        { .xyz = a, .rgb = GREEN, .rgb_components = 3, .offsets = o1, .R = 1,
          .side_at_unit_w = (float)n },
        { .xyz = b3, .rgb = RED, .rgb_components = 3, .offsets = o1, .R = 1,
          .side_at_unit_w = (float)n },
      };
      render(&m, &v, bl, 2, 1, 1, NULL);
      expect_clear(&e);
      expect_square(&e, X, Y, n, GREEN, 0.5);
      CHECK_INT(COMPARE(&m, &e, "tie across blocks"), 0);
      CHECK_INT(m.particles, 2);
      at(b3, X, Y, 0.25, W, H);
      render(&m, &v, bl, 2, 1, 1, NULL);
      expect_clear(&e);
      expect_square(&e, X, Y, n, RED, 0.25);
      CHECK_INT(COMPARE(&m, &e, "nearer in block 1"), 0);
    }
  }
  /* Per pixel: a near 1-pixel square over a far 3-pixel one, both orders. */
  for (int order = 0; order < 2; order++)
  {
    float xyz[6];
    at(xyz + 3 * order, X, Y, 0.25, W, H);
    at(xyz + 3 * (1 - order), X, Y, 0.75, W, H);
    /* A block has one side: two blocks of one particle each. */
    const int64_t o1[2] = { 0, 1 };
    pbvr_splat_block bl[2] = {
      { .xyz = xyz, .rgb = order ? GREEN : RED, .rgb_components = 3, .offsets = o1, .R = 1,
        .side_at_unit_w = order ? 3.0f : 1.0f },
      { .xyz = xyz + 3, .rgb = order ? RED : GREEN, .rgb_components = 3, .offsets = o1, .R = 1,
        .side_at_unit_w = order ? 1.0f : 3.0f },
    };
    render(&m, &v, bl, 2, 1, 1, NULL);
    expect_clear(&e);
    expect_square(&e, X, Y, 3, GREEN, 0.75);
    expect_set(&e, 5, 9, RED, 0.25);
    CHECK_INT(COMPARE(&m, &e, "near small over far large"), 0);
  }
  /* Across passes: the sum of both, 2 hits. */
  {
    float xyz[6];
    unsigned char rgb[6];
    const int64_t off[3] = { 0, 1, 2 };
    at(xyz, X, Y, 0.25, W, H);
    at(xyz + 3, X, Y, 0.75, W, H);
    memcpy(rgb, RED, 3);
    memcpy(rgb + 3, GREEN, 3);
    run(&m, &v, xyz, rgb, off, 2, 1.0f);
    expect_clear(&e);
    expect_add(&e, 5, 9, RED, 0.25);
    expect_add(&e, 5, 9, GREEN, 0.75);
    CHECK_INT(COMPARE(&m, &e, "two passes"), 0);
    const int q = 9 * W + 5;
    CHECK_DBL(m.sum[4 * q + 3], 2.0);
    CHECK_DBL(m.depth[q], 1.0);
  }
  img_free(&m);
  free(e.c);
}

/* --------------------------------------------------------- 4. scene depth */

static void test_scene(void)
{
  enum { W = 16, H = 16 };
  pbvr_splat_view v;
  view_init(&v, W, H);
  float scene[W * H];
  for (int q = 0; q < W * H; q++)
    scene[q] = (q % W) < W / 2 ? 0.5f : 1.0f;
  v.scene_depth = scene;
  img m = img_new(W, H);
  expect e = expect_new(W, H);
  const int64_t off[2] = { 0, 1 };
  float xyz[3];
  /* A square of 16 over the whole image. */
  const double depths[3] = { 0.25, 0.75, 0.5 };
  for (int k = 0; k < 3; k++)
  {
    at(xyz, 8.0, 8.0, depths[k], W, H);
    run(&m, &v, xyz, RED, off, 1, 16.0f);
    expect_clear(&e);
    for (int y = 0; y < H; y++)
      for (int x = 0; x < W; x++)
        if (depths[k] < scene[y * W + x])
          expect_add(&e, x, y, RED, depths[k]);
    CHECK_INT(COMPARE(&m, &e, "scene depth, large square"), 0);
  }
  /* Squares of one pixel on either half, and one exactly at the scene. */
  {
    float x4[12];
    unsigned char c4[12];
    const int64_t o4[2] = { 0, 4 };
    at(x4, 3.5, 3.5, 0.75, W, H);
    at(x4 + 3, 12.5, 3.5, 0.75, W, H);
    at(x4 + 6, 3.5, 12.5, 0.5, W, H);
    at(x4 + 9, 4.5, 12.5, 0.25, W, H);
    for (int i = 0; i < 4; i++)
      memcpy(c4 + 3 * i, i % 2 ? GREEN : BLUE, 3);
    run(&m, &v, x4, c4, o4, 1, 1.0f);
    expect_clear(&e);
    expect_add(&e, 12, 3, GREEN, 0.75);
    expect_add(&e, 4, 12, GREEN, 0.25);
    CHECK_INT(COMPARE(&m, &e, "scene depth, single pixels"), 0);
    /* A scene all at 1 keeps all four. */
    for (int q = 0; q < W * H; q++)
      scene[q] = 1.0f;
    run(&m, &v, x4, c4, o4, 1, 1.0f);
    expect_add(&e, 3, 3, BLUE, 0.75);
    expect_add(&e, 3, 12, BLUE, 0.5);
    CHECK_INT(COMPARE(&m, &e, "scene all 1"), 0);
  }
  /* The far plane (depth exactly 1) is not kept, as OpenGL's LESS against
   * a pass cleared to 1 does not keep it: without a scene, with a scene
   * all at 1, and with a scene nearer elsewhere only. */
  {
    at(xyz, 8.5, 8.5, 1.0, W, H);
    for (int k = 0; k < 3; k++)
    {
      for (int q = 0; q < W * H; q++)
        scene[q] = (k == 2 && q == 0) ? 0.5f : 1.0f;
      v.scene_depth = k == 0 ? NULL : scene;
      run(&m, &v, xyz, RED, off, 1, 1.0f);
      CHECK_MSG(is_zero(&m), "a particle at depth 1 is drawn (scene case %d)", k);
    }
    v.scene_depth = scene;
  }
  img_free(&m);
  free(e.c);
}

/* ----------------------------------------------------------- 5. clipping */

static void test_clipping(void)
{
  enum { W = 16, H = 16 };
  pbvr_splat_view v;
  view_init(&v, W, H);
  img m = img_new(W, H);
  expect e = expect_new(W, H);
  const int64_t off[2] = { 0, 1 };
  /* Outside: x, y, z beyond ±w by 1/16 (the squares of 3 would reach the
   * border pixels: x_w = 17 covers column 15). */
  const float outside[6][3] = { { 1.0625f, 0.0f, 0.0f }, { -1.0625f, 0.0f, 0.0f },
    { 0.0f, 1.0625f, 0.0f }, { 0.0f, -1.0625f, 0.0f }, { 0.0f, 0.0f, 1.0625f },
    { 0.0f, 0.0f, -1.0625f } };
  for (int k = 0; k < 6; k++)
  {
    run(&m, &v, outside[k], RED, off, 1, 3.0f);
    CHECK_MSG(is_zero(&m), "particle %d outside the clip volume drawn", k);
    CHECK_INT(m.particles, 1);
  }
  CHECK_INT(first_pixel(17.0, 3), 15);
  /* w = 0 (clip (0, 0, 0, 0)) and w < 0 (clip = -model, w = -1: the NDC
   * point (0.5, 0.5, 0.5) would be inside). */
  {
    pbvr_splat_view v0 = v;
    v0.mcdc[15] = 0.0;
    const float origin[3] = { 0.0f, 0.0f, 0.0f }, half[3] = { 0.5f, 0.5f, 0.5f };
    run(&m, &v0, origin, RED, off, 1, 3.0f);
    CHECK_MSG(is_zero(&m), "w = 0 drawn");
    for (int k = 0; k < 4; k++)
      v0.mcdc[5 * k] = -1.0;
    run(&m, &v0, half, RED, off, 1, 3.0f);
    CHECK_MSG(is_zero(&m), "w < 0 drawn");
    run(&m, &v0, origin, RED, off, 1, 3.0f);
    CHECK_MSG(is_zero(&m), "w < 0 drawn (origin)");
  }
  /* On the border of the clip volume: drawn, cut to the image. */
  {
    float xyz[3] = { 1.0f, 0.0f, 0.0f };
    run(&m, &v, xyz, RED, off, 1, 3.0f);
    expect_clear(&e);
    expect_square(&e, 16.0, 8.0, 3, RED, 0.5); /* columns 14, 15 (16 cut), rows 6-8 */
    CHECK_INT(COMPARE(&m, &e, "x = w"), 0);
    int where = -1;
    CHECK_INT(hit_pixels(&m, &where), 6);
    const float corner[3] = { -1.0f, -1.0f, -1.0f }; /* depth 0: the near plane */
    run(&m, &v, corner, RED, off, 1, 3.0f);
    expect_clear(&e);
    expect_add(&e, 0, 0, RED, 0.0);
    CHECK_INT(COMPARE(&m, &e, "corner (-w, -w), z = -w"), 0);
    const float top[3] = { 1.0f, 1.0f, 0.5f };
    run(&m, &v, top, RED, off, 1, 3.0f);
    expect_clear(&e);
    expect_square(&e, 16.0, 16.0, 3, RED, 0.75);
    CHECK_INT(COMPARE(&m, &e, "corner (w, w)"), 0);
    CHECK_INT(hit_pixels(&m, &where), 4);
  }
  /* Squares larger than the image, centred inside and near the border. */
  {
    float xyz[3];
    at(xyz, 8.0, 8.0, 0.5, W, H);
    run(&m, &v, xyz, GREEN, off, 1, 40.0f);
    int where = -1;
    CHECK_INT(hit_pixels(&m, &where), W * H);
    at(xyz, 15.5, 0.5, 0.5, W, H);
    run(&m, &v, xyz, GREEN, off, 1, 40.0f);
    CHECK_INT(hit_pixels(&m, &where), W * H);
    expect_clear(&e);
    expect_square(&e, 15.5, 0.5, 40, GREEN, 0.5);
    CHECK_INT(COMPARE(&m, &e, "side 40 at a corner"), 0);
  }
  /* max_side caps the side: 10 -> 4; a huge side -> max_side. */
  {
    float xyz[3];
    at(xyz, 8.0, 8.0, 0.5, W, H);
    pbvr_splat_view v4 = v;
    v4.max_side = 4;
    run(&m, &v4, xyz, BLUE, off, 1, 10.0f);
    expect_clear(&e);
    expect_square(&e, 8.0, 8.0, 4, BLUE, 0.5);
    CHECK_INT(COMPARE(&m, &e, "max_side 4"), 0);
    run(&m, &v4, xyz, BLUE, off, 1, 1e9f);
    CHECK_INT(COMPARE(&m, &e, "side 1e9, max_side 4"), 0);
    v4.max_side = 5;
    run(&m, &v4, xyz, BLUE, off, 1, 1e9f);
    expect_clear(&e);
    expect_square(&e, 8.0, 8.0, 5, BLUE, 0.5);
    CHECK_INT(COMPARE(&m, &e, "side 1e9, max_side 5"), 0);
  }
  img_free(&m);
  free(e.c);
}

/* -------------------------------------------------------- 6. determinism */

/* A naive reference: each pass on its own, the pixel's winner the first
 * particle with the strictly smallest depth below the pass's 1 and the
 * scene, colours in double. The projection and the rounding use the
 * float arithmetic of the header's description in the implementation's
 * order (the perspective divide as a product with 1/w), so that hits match
 * exactly. */
static void ref_colour(const pbvr_splat_view* v, const pbvr_splat_block* b, int64_t i,
  double c[3])
{
  c[0] = c[1] = c[2] = 1.0;
  if (b->scalar && v->lut)
  {
    double s = b->scalar[i];
    if (v->lut_log)
      s = log10(s > 1e-38 ? s : 1e-38);
    const double span = v->lut_range[1] - v->lut_range[0];
    const double t = span > 0.0 ? (s - v->lut_range[0]) / span : 0.0;
    double u = t * v->lut_size - 0.5;
    u = u < 0.0 ? 0.0 : (u > v->lut_size - 1 ? v->lut_size - 1 : u);
    int k = (int)floor(u);
    if (k > v->lut_size - 2)
      k = v->lut_size - 2 < 0 ? 0 : v->lut_size - 2;
    const double a = u - k;
    const unsigned char* e0 = v->lut + 4 * k;
    const unsigned char* e1 = v->lut_size > 1 ? e0 + 4 : e0;
    for (int j = 0; j < 3; j++)
      c[j] = (e0[j] + a * (e1[j] - e0[j])) / 255.0;
  }
  else if (b->rgb)
    for (int j = 0; j < 3; j++)
      c[j] = b->rgb[(int64_t)b->rgb_components * i + j] / 255.0;
  if (v->shading && b->normal)
  {
    const float* n = b->normal + 3 * i;
    const double* N = v->normal_matrix;
    double nv[3], L[3] = { 0.0, 0.0, 1.0 };
    for (int j = 0; j < 3; j++)
      nv[j] = N[3 * j] * n[0] + N[3 * j + 1] * n[1] + N[3 * j + 2] * n[2];
    const double len = sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
    double lambert = 1.0;
    if (len > 0.0)
    {
      if (!v->parallel)
      {
        const float* p = b->xyz + 3 * i;
        const double* V = v->mcvc;
        for (int j = 0; j < 3; j++)
          L[j] = -(V[4 * j] * p[0] + V[4 * j + 1] * p[1] + V[4 * j + 2] * p[2] + V[4 * j + 3]);
        const double ll = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
        for (int j = 0; j < 3; j++)
          L[j] /= ll;
      }
      lambert = fabs(nv[0] * L[0] + nv[1] * L[1] + nv[2] * L[2]) / len;
    }
    double k = v->ambient + v->diffuse * lambert;
    k = k < 0.0 ? 0.0 : (k > 1.0 ? 1.0 : k);
    for (int j = 0; j < 3; j++)
      c[j] *= k;
  }
  for (int j = 0; j < 3; j++)
    c[j] = c[j] < 0.0 ? 0.0 : (c[j] > 1.0 ? 1.0 : c[j]);
}

static void reference(const pbvr_splat_view* v, const pbvr_splat_block* blocks, int nb,
  int passes, double* rsum, double* rdepth, int64_t* particles)
{
  const int W = v->width, H = v->height, P = W * H;
  float* best = malloc(sizeof(float) * P);
  int* who_block = malloc(sizeof(int) * P);
  int64_t* who = malloc(sizeof(int64_t) * P);
  memset(rsum, 0, 4 * sizeof(double) * P);
  memset(rdepth, 0, sizeof(double) * P);
  *particles = 0;
  for (int j = 0; j < nb; j++)
    passes = passes < blocks[j].R ? passes : blocks[j].R;
  float M[16];
  for (int k = 0; k < 16; k++)
    M[k] = (float)v->mcdc[k];
  const float half_w = 0.5f * (float)W, half_h = 0.5f * (float)H;
  for (int r = 0; r < passes; r++)
  {
    for (int q = 0; q < P; q++)
    {
      best[q] = 1.0f;
      who[q] = -1;
    }
    for (int j = 0; j < nb; j++)
    {
      const pbvr_splat_block* b = &blocks[j];
      *particles += b->offsets[r + 1] - b->offsets[r];
      for (int64_t i = b->offsets[r]; i < b->offsets[r + 1]; i++)
      {
        const float* p = b->xyz + 3 * i;
        const float x = p[0], y = p[1], z = p[2];
        const float cw = M[12] * x + M[13] * y + M[14] * z + M[15];
        const float cx = M[0] * x + M[1] * y + M[2] * z + M[3];
        const float cy = M[4] * x + M[5] * y + M[6] * z + M[7];
        const float cz = M[8] * x + M[9] * y + M[10] * z + M[11];
        if (!(cw > 0.0f && cx >= -cw && cx <= cw && cy >= -cw && cy <= cw && cz >= -cw && cz <= cw))
          continue;
        float s = b->side_at_unit_w / cw;
        s = s < 65536.0f ? s : 65536.0f;
        const float f = floorf(s);
        const float up = (s * s - f * f) / (2.0f * f + 1.0f);
        int n = (int)f + (pbvr_splat_uniform(p, v->seed) < up);
        n = n < v->max_side ? n : v->max_side;
        if (n < 1)
          continue;
        const float inv = 1.0f / cw;
        const float xw = (cx * inv + 1.0f) * half_w, yw = (cy * inv + 1.0f) * half_h;
        const float zw = cz * inv * 0.5f + 0.5f;
        const int x0 = first_pixel(xw, n), y0 = first_pixel(yw, n);
        for (int py = y0 < 0 ? 0 : y0; py < y0 + n && py < H; py++)
          for (int px = x0 < 0 ? 0 : x0; px < x0 + n && px < W; px++)
          {
            const int q = py * W + px;
            if (zw < best[q] && (!v->scene_depth || zw < v->scene_depth[q]))
            {
              best[q] = zw;
              who[q] = i;
              who_block[q] = j;
            }
          }
      }
    }
    for (int q = 0; q < P; q++)
      if (who[q] >= 0)
      {
        double c[3];
        ref_colour(v, &blocks[who_block[q]], who[q], c);
        for (int j = 0; j < 3; j++)
          rsum[4 * q + j] += c[j];
        rsum[4 * q + 3] += 1.0;
        rdepth[q] += best[q];
      }
  }
  free(best);
  free(who_block);
  free(who);
}

static int same(const img* a, const img* b)
{
  const size_t P = (size_t)a->w * a->h;
  return a->particles == b->particles && memcmp(a->sum, b->sum, 4 * P * sizeof(float)) == 0 &&
    memcmp(a->depth, b->depth, P * sizeof(float)) == 0;
}

static void test_determinism(void)
{
  enum { W = 128, H = 96, R = 16, NA = 50000, NB = 20000 };
  test_rng rng = { 20240611u };
  float* xa = malloc(3 * sizeof(float) * NA);
  float* sa = malloc(sizeof(float) * NA);
  float* xb = malloc(3 * sizeof(float) * NB);
  float* nb = malloc(3 * sizeof(float) * NB);
  unsigned char* cb = malloc(4 * (size_t)NB);
  unsigned char lut[4 * 256];
  for (int k = 0; k < 4 * 256; k++)
    lut[k] = (unsigned char)(test_next(&rng) >> 56);
  for (int i = 0; i < NA; i++)
  {
    xa[3 * i] = (float)test_range(&rng, -1.3, 1.3);
    xa[3 * i + 1] = (float)test_range(&rng, -1.3, 1.3);
    xa[3 * i + 2] = (float)test_range(&rng, -1.0, 1.0);
    sa[i] = (float)test_range(&rng, -0.1, 1.1);
  }
  for (int i = 0; i < NB; i++)
  {
    for (int j = 0; j < 3; j++)
    {
      xb[3 * i + j] = (float)test_range(&rng, j < 2 ? -1.3 : -1.0, j < 2 ? 1.3 : 1.0);
      nb[3 * i + j] = i % 97 == 0 ? 0.0f : (float)test_range(&rng, -1.0, 1.0);
    }
    for (int j = 0; j < 4; j++)
      cb[4 * i + j] = (unsigned char)(test_next(&rng) >> 56);
  }
  /* Pass offsets: uneven, pass 5 of A and pass 9 of B empty. */
  int64_t oa[R + 1], ob[R + 1];
  oa[0] = ob[0] = 0;
  for (int r = 1; r < R; r++)
  {
    oa[r] = r == 6 ? oa[r - 1] : (int64_t)(NA * (r + 0.4 * test_uniform(&rng) - 0.2) / R);
    ob[r] = r == 10 ? ob[r - 1] : (int64_t)(NB * (r + 0.4 * test_uniform(&rng) - 0.2) / R);
    if (oa[r] < oa[r - 1])
      oa[r] = oa[r - 1];
    if (ob[r] < ob[r - 1])
      ob[r] = ob[r - 1];
  }
  oa[R] = NA;
  ob[R] = NB;
  pbvr_splat_block blocks[2] = {
    { .xyz = xa, .scalar = sa, .offsets = oa, .R = R, .side_at_unit_w = 3.0f },
    { .xyz = xb, .rgb = cb, .rgb_components = 4, .normal = nb, .offsets = ob, .R = R,
      .side_at_unit_w = 3.0f },
  };
  /* Perspective: w = 3.5 + 2.5 z in [1, 6], sides 3 / w in [0.5, 3];
   * some particles outside in x, y and (z: 1.2 z < -w at z = -1) in z. */
  pbvr_splat_view v;
  view_init(&v, W, H);
  const double mcdc[16] = { 1.0, 0.1, 0.0, 0.05, 0.0, 0.9, 0.05, -0.02, 0.0, 0.0, 1.2, 0.0, 0.0,
    0.0, 2.5, 3.5 };
  memcpy(v.mcdc, mcdc, sizeof mcdc);
  const double ca = cos(0.3), sn = sin(0.3);
  const double mcvc[16] = { ca, 0.0, sn, 0.1, 0.0, 1.0, 0.0, -0.2, -sn, 0.0, ca, -4.0, 0.0, 0.0,
    0.0, 1.0 };
  memcpy(v.mcvc, mcvc, sizeof mcvc);
  const double nm[9] = { ca, 0.0, sn, 0.0, 1.0, 0.0, -sn, 0.0, ca };
  memcpy(v.normal_matrix, nm, sizeof nm);
  v.parallel = 0;
  v.shading = 1;
  v.ambient = 0.3f;
  v.diffuse = 0.6f;
  v.seed = 12345;
  v.lut = lut;
  v.lut_size = 256;
  v.lut_range[0] = 0.0;
  v.lut_range[1] = 1.0;
  float* scene = malloc(sizeof(float) * W * H);
  for (int q = 0; q < W * H; q++)
    scene[q] = q % 7 == 0 ? 1.0f : (float)test_range(&rng, 0.2, 1.0);

  img base = img_new(W, H), m = img_new(W, H), small = img_new(16, 16);
  double* rsum = malloc(4 * sizeof(double) * W * H);
  double* rdepth = malloc(sizeof(double) * W * H);
  pbvr_splat_workspace* ws = pbvr_splat_workspace_new();
  CHECK(ws != NULL);
  for (int with_scene = 0; with_scene < 2; with_scene++)
  {
    v.scene_depth = with_scene ? scene : NULL;
    render(&base, &v, blocks, 2, R, 1, NULL);
    CHECK_INT(base.particles, NA + NB);
    const int threads[3] = { 2, 3, 0 };
    for (int t = 0; t < 3; t++)
    {
      render(&m, &v, blocks, 2, R, threads[t], NULL);
      CHECK_MSG(same(&m, &base), "threads %d differ from 1 (scene %d)", threads[t], with_scene);
    }
    for (int k = 0; k < 2; k++)
    {
      render(&m, &v, blocks, 2, R, 3, ws);
      CHECK_MSG(same(&m, &base), "workspace, render %d (scene %d)", k, with_scene);
    }
    /* The workspace across image sizes, and left with zero sums. */
    {
      pbvr_splat_view vs;
      view_init(&vs, 16, 16);
      float one[3];
      at(one, 8.5, 8.5, 0.5, 16, 16);
      const int64_t o1[2] = { 0, 1 };
      pbvr_splat_block b1 = { .xyz = one, .rgb = RED, .rgb_components = 3, .offsets = o1, .R = 1,
        .side_at_unit_w = 1.0f };
      render(&small, &vs, &b1, 1, 1, 3, ws);
      int where = -1;
      CHECK_INT(hit_pixels(&small, &where), 1);
      CHECK_DBL(small.sum[4 * (8 * 16 + 8)], (float)(RED[0] * 257 / 65535.0));
      CHECK_DBL(small.sum[4 * (8 * 16 + 8) + 3], 1.0);
      render(&m, &v, blocks, 2, R, 2, ws);
      CHECK_MSG(same(&m, &base), "workspace after another size (scene %d)", with_scene);
    }
    /* The reference. */
    int64_t rp = 0;
    reference(&v, blocks, 2, R, rsum, rdepth, &rp);
    CHECK_INT(rp, base.particles);
    int bad_hits = 0, bad_colour = 0, bad_depth = 0, hit = 0, multi = 0;
    for (int q = 0; q < W * H; q++)
    {
      const double h = rsum[4 * q + 3];
      bad_hits += base.sum[4 * q + 3] != (float)h;
      hit += h > 0.0;
      multi += h > 1.0;
      for (int j = 0; j < 3; j++)
        bad_colour += !(fabs(base.sum[4 * q + j] - rsum[4 * q + j]) <= h * 2.0 / 65535 + 4e-6);
      bad_depth += !(fabs(base.depth[q] - rdepth[q]) <= h * 0x1p-32 + rdepth[q] * 0x1p-24);
    }
    CHECK_MSG(bad_hits == 0, "%d pixels' hits differ from the reference (scene %d)", bad_hits,
      with_scene);
    CHECK_MSG(bad_colour == 0, "%d colours differ from the reference (scene %d)", bad_colour,
      with_scene);
    CHECK_MSG(bad_depth == 0, "%d depths differ from the reference (scene %d)", bad_depth,
      with_scene);
    /* The scene is not trivial: most pixels hit, many by several passes. */
    CHECK(hit > W * H / 2 && multi > W * H / 4);
    /* Fewer passes than threads: each pass is shared out among the threads
     * and their images merged; the same bytes as one thread, and the
     * reference's hits. */
    for (int passes = 1; passes <= 2; passes++)
    {
      render(&base, &v, blocks, 2, passes, 1, NULL);
      const int shared[3] = { 2, 3, 5 };
      for (int t = 0; t < 3; t++)
      {
        render(&m, &v, blocks, 2, passes, shared[t], ws);
        CHECK_MSG(same(&m, &base), "%d passes on %d threads differ from 1 (scene %d)", passes,
          shared[t], with_scene);
      }
      reference(&v, blocks, 2, passes, rsum, rdepth, &rp);
      int differ = 0;
      for (int q = 0; q < W * H; q++)
        differ += base.sum[4 * q + 3] != (float)rsum[4 * q + 3];
      CHECK_MSG(differ == 0 && rp == base.particles,
        "%d passes: %d pixels' hits differ from the reference (scene %d)", passes, differ,
        with_scene);
    }
  }
  pbvr_splat_workspace_free(ws);
  pbvr_splat_workspace_free(NULL);
  free(rsum);
  free(rdepth);
  free(scene);
  img_free(&base);
  img_free(&m);
  img_free(&small);
  free(xa);
  free(sa);
  free(xb);
  free(nb);
  free(cb);
}

/* ------------------------------------------------------- 7. accumulation */

static void test_accumulation(void)
{
  enum { W = 16, H = 16, R = 144 };
  pbvr_splat_view v;
  view_init(&v, W, H);
  img m = img_new(W, H);
  float xyz[3 * R];
  unsigned char rgb[3 * R];
  int64_t off[R + 1];
  for (int r = 0; r <= R; r++)
    off[r] = r;
  /* The same colour every pass, then another colour every pass. */
  for (int varied = 0; varied < 2; varied++)
  {
    uint64_t want[3] = { 0, 0, 0 };
    for (int r = 0; r < R; r++)
    {
      at(xyz + 3 * r, 8.5, 8.5, 0.625, W, H);
      const unsigned char c[3] = { 200, 100, 37 };
      for (int j = 0; j < 3; j++)
      {
        rgb[3 * r + j] = varied ? (unsigned char)((r * (7 + 2 * j) + 11 * j) % 256) : c[j];
        want[j] += rgb[3 * r + j] * 257u;
      }
    }
    const int threads[3] = { 1, 3, 0 };
    for (int t = 0; t < 3; t++)
    {
      pbvr_splat_block b = { .xyz = xyz, .rgb = rgb, .rgb_components = 3, .offsets = off, .R = R,
        .side_at_unit_w = 1.0f };
      render(&m, &v, &b, 1, R, threads[t], NULL);
      const int q = 8 * W + 8;
      for (int j = 0; j < 3; j++)
        CHECK_DBL(m.sum[4 * q + j], (float)((double)want[j] / 65535.0));
      if (!varied)
        CHECK_DBL(m.sum[4 * q], (float)(200.0 * 257 * 144 / 65535.0));
      CHECK_DBL(m.sum[4 * q + 3], 144.0);
      CHECK_DBL(m.depth[q], 90.0);
      CHECK_INT(m.particles, R);
      int where = -1;
      CHECK_INT(hit_pixels(&m, &where), 1);
    }
  }
  /* A depth that is not dyadic: 144 times within 144 · 2^-32 (the 32-bit
   * fixed point) plus the float rounding of the sum (2^-24 relative). */
  {
    for (int r = 0; r < R; r++)
      xyz[3 * r + 2] = 0.1f;
    const float zw = 0.1f * 0.5f + 0.5f;
    pbvr_splat_block b = { .xyz = xyz, .rgb = rgb, .rgb_components = 3, .offsets = off, .R = R,
      .side_at_unit_w = 1.0f };
    render(&m, &v, &b, 1, R, 2, NULL);
    CHECK_NEAR(m.depth[8 * W + 8], 144.0 * zw, 144 * 0x1p-32 + 144.0 * 0x1p-24);
  }
  img_free(&m);
}

/* --------------------------------------------------------------- 8. LUT */

/* The colour of one particle of side 1 at the image's middle. */
static void colour_of(const pbvr_splat_view* v, const float* xyz, const float* scalar,
  const unsigned char* rgb, int comps, const float* normal, float out[3])
{
  img m = img_new(v->width, v->height);
  const int64_t off[2] = { 0, 1 };
  pbvr_splat_block b = { .xyz = xyz, .scalar = scalar, .rgb = rgb, .rgb_components = comps,
    .normal = normal, .offsets = off, .R = 1, .side_at_unit_w = 1.0f };
  render(&m, v, &b, 1, 1, 1, NULL);
  int q = -1;
  CHECK_INT(hit_pixels(&m, &q), 1);
  if (q >= 0)
  {
    CHECK_DBL(m.sum[4 * q + 3], 1.0);
    for (int j = 0; j < 3; j++)
      out[j] = m.sum[4 * q + j];
  }
  else
    out[0] = out[1] = out[2] = -1.0f;
  img_free(&m);
}

/* Exact: the 16-bit value of a byte (byte · 257 / 65535). */
static void check_bytes_at(const float c[3], const unsigned char b[3], const char* what, int line)
{
  for (int j = 0; j < 3; j++)
    CHECK_MSG(c[j] == (float)(b[j] * 257 / 65535.0), "%s (line %d): channel %d %.9g, expected %d/255",
      what, line, j, c[j], b[j]);
}
#define CHECK_BYTES(c, b, what) check_bytes_at((c), (b), (what), __LINE__)

static void check_near3_at(const float c[3], double r, double g, double b, const char* what,
  int line)
{
  const double w[3] = { r, g, b };
  for (int j = 0; j < 3; j++)
    CHECK_MSG(fabs(c[j] - w[j]) <= 1.0 / 65535, "%s (line %d): channel %d %.9g, expected %.9g",
      what, line, j, c[j], w[j]);
}
#define CHECK_NEAR3(c, r, g, b, what) check_near3_at((c), (r), (g), (b), (what), __LINE__)

static void test_lut(void)
{
  enum { W = 16, H = 16 };
  pbvr_splat_view v;
  view_init(&v, W, H);
  /* Neighbours' sums even: their means are whole bytes. Alphas vary (they
   * do not enter the colour). */
  const unsigned char lut[16] = { 10, 200, 0, 255, 50, 100, 254, 0, 250, 0, 100, 128, 0, 60, 30,
    7 };
  const unsigned char mean01[3] = { 30, 150, 127 }, mean12[3] = { 150, 50, 177 },
                      mean23[3] = { 125, 30, 65 };
  v.lut = lut;
  v.lut_size = 4;
  v.lut_range[0] = 2.0;
  v.lut_range[1] = 6.0;
  float xyz[3], c[3];
  at(xyz, 8.5, 8.5, 0.5, W, H);
  const unsigned char rgb[3] = { 1, 2, 3 };
  /* Middles 2.5, 3.5, 4.5, 5.5; halfway 3, 4, 5; clamped outside. */
  const float mids[4] = { 2.5f, 3.5f, 4.5f, 5.5f };
  for (int k = 0; k < 4; k++)
  {
    colour_of(&v, xyz, mids + k, rgb, 3, NULL, c);
    CHECK_BYTES(c, lut + 4 * k, "entry middle");
  }
  const float halves[3] = { 3.0f, 4.0f, 5.0f };
  const unsigned char* means[3] = { mean01, mean12, mean23 };
  for (int k = 0; k < 3; k++)
  {
    colour_of(&v, xyz, halves + k, NULL, 3, NULL, c);
    CHECK_BYTES(c, means[k], "halfway");
  }
  const float low[4] = { -100.0f, 1.0f, 2.0f, 2.25f }, high[4] = { 5.75f, 6.0f, 7.0f, 1e30f };
  for (int k = 0; k < 4; k++)
  {
    colour_of(&v, xyz, low + k, NULL, 3, NULL, c);
    CHECK_BYTES(c, lut, "below the first middle");
    colour_of(&v, xyz, high + k, NULL, 3, NULL, c);
    CHECK_BYTES(c, lut + 12, "above the last middle");
  }
  /* A quarter of the way from entry 0 to 1. */
  {
    const float s = 3.25f;
    colour_of(&v, xyz, &s, NULL, 3, NULL, c);
    CHECK_NEAR3(c, (10 + 0.75 * 40) / 255.0, (200 - 0.75 * 100) / 255.0, (0.75 * 254) / 255.0,
      "three quarters");
  }
  /* log10: range [10, 10^4] given as [1, 4]; 3 entries, middles at 10^1.5,
   * 10^2.5, 10^3.5. */
  {
    pbvr_splat_view vl = v;
    vl.lut_size = 3;
    vl.lut_log = 1;
    vl.lut_range[0] = 1.0;
    vl.lut_range[1] = 4.0;
    const float mid[3] = { 31.6227766f, 316.227766f, 3162.27766f };
    for (int k = 0; k < 3; k++)
    {
      colour_of(&vl, xyz, mid + k, NULL, 3, NULL, c);
      CHECK_NEAR3(c, lut[4 * k] / 255.0, lut[4 * k + 1] / 255.0, lut[4 * k + 2] / 255.0,
        "log middle");
    }
    const float s100 = 100.0f, s1000 = 1000.0f;
    colour_of(&vl, xyz, &s100, NULL, 3, NULL, c);
    CHECK_NEAR3(c, mean01[0] / 255.0, mean01[1] / 255.0, mean01[2] / 255.0, "log halfway 0-1");
    colour_of(&vl, xyz, &s1000, NULL, 3, NULL, c);
    CHECK_NEAR3(c, mean12[0] / 255.0, mean12[1] / 255.0, mean12[2] / 255.0, "log halfway 1-2");
    const float lo[4] = { 10.0f, 5.0f, 0.0f, -3.0f }, hi[2] = { 1e5f, 1e30f };
    for (int k = 0; k < 4; k++)
    {
      colour_of(&vl, xyz, lo + k, NULL, 3, NULL, c);
      CHECK_BYTES(c, lut, "log below");
    }
    for (int k = 0; k < 2; k++)
    {
      colour_of(&vl, xyz, hi + k, NULL, 3, NULL, c);
      CHECK_BYTES(c, lut + 8, "log above");
    }
  }
  /* One entry: that entry everywhere. */
  {
    pbvr_splat_view v1 = v;
    v1.lut_size = 1;
    const float s[3] = { -5.0f, 4.0f, 100.0f };
    for (int k = 0; k < 3; k++)
    {
      colour_of(&v1, xyz, s + k, NULL, 3, NULL, c);
      CHECK_BYTES(c, lut, "one entry");
    }
  }
  /* Precedence: LUT (with scalars) over RGB over white. */
  {
    const float s = 2.5f;
    colour_of(&v, xyz, &s, rgb, 3, NULL, c);
    CHECK_BYTES(c, lut, "LUT over RGB");
    colour_of(&v, xyz, NULL, rgb, 3, NULL, c);
    CHECK_BYTES(c, rgb, "no scalars: RGB");
    pbvr_splat_view vn = v;
    vn.lut = NULL;
    colour_of(&vn, xyz, &s, rgb, 3, NULL, c);
    CHECK_BYTES(c, rgb, "no LUT: RGB");
    colour_of(&vn, xyz, &s, NULL, 3, NULL, c);
    CHECK_BYTES(c, WHITE, "no LUT, no RGB: white");
    colour_of(&v, xyz, NULL, NULL, 3, NULL, c);
    CHECK_BYTES(c, WHITE, "no scalars, no RGB: white");
  }
  /* Four bytes a particle: the second particle's colour at bytes 4-6. */
  {
    img m = img_new(W, H);
    float x2[6];
    at(x2, 2.5, 2.5, 0.5, W, H);
    at(x2 + 3, 12.5, 12.5, 0.5, W, H);
    const unsigned char rgba[8] = { 11, 22, 33, 44, 55, 66, 77, 88 };
    const int64_t off[2] = { 0, 2 };
    pbvr_splat_block b = { .xyz = x2, .rgb = rgba, .rgb_components = 4, .offsets = off, .R = 1,
      .side_at_unit_w = 1.0f };
    render(&m, &v, &b, 1, 1, 1, NULL);
    expect e = expect_new(W, H);
    expect_add(&e, 2, 2, rgba, 0.5);
    expect_add(&e, 12, 12, rgba + 4, 0.5);
    CHECK_INT(COMPARE(&m, &e, "4 components"), 0);
    free(e.c);
    img_free(&m);
  }
}

/* ----------------------------------------------------------- 9. shading */

static void test_shading(void)
{
  enum { W = 16, H = 16 };
  pbvr_splat_view v;
  view_init(&v, W, H);
  v.shading = 1; /* ambient 0.25, diffuse 0.5, parallel */
  float xyz[3], c[3];
  at(xyz, 8.5, 8.5, 0.5, W, H);
  const double s60 = sqrt(3.0) / 2.0, c60 = 0.5;
  const float facing[3] = { 0.0f, 0.0f, 1.0f }, away[3] = { 0.0f, 0.0f, -1.0f },
              long_n[3] = { 0.0f, 0.0f, 3.0f }, side_n[3] = { 1.0f, 0.0f, 0.0f },
              at60[3] = { (float)s60, 0.0f, (float)c60 }, zero[3] = { 0.0f, 0.0f, 0.0f },
              up[3] = { 0.0f, 1.0f, 0.0f };
  colour_of(&v, xyz, NULL, NULL, 3, facing, c);
  CHECK_NEAR3(c, 0.75, 0.75, 0.75, "facing");
  colour_of(&v, xyz, NULL, NULL, 3, away, c);
  CHECK_NEAR3(c, 0.75, 0.75, 0.75, "facing away (|N.L|)");
  colour_of(&v, xyz, NULL, NULL, 3, long_n, c);
  CHECK_NEAR3(c, 0.75, 0.75, 0.75, "normal of length 3");
  colour_of(&v, xyz, NULL, NULL, 3, at60, c);
  CHECK_NEAR3(c, 0.5, 0.5, 0.5, "60 degrees");
  colour_of(&v, xyz, NULL, NULL, 3, side_n, c);
  CHECK_NEAR3(c, 0.25, 0.25, 0.25, "90 degrees: ambient");
  /* A zero normal: Lambert 1 (the shader's rule). */
  colour_of(&v, xyz, NULL, NULL, 3, zero, c);
  CHECK_NEAR3(c, 0.75, 0.75, 0.75, "zero normal");
  const unsigned char rgb[3] = { 200, 100, 40 };
  colour_of(&v, xyz, NULL, rgb, 3, at60, c);
  CHECK_NEAR3(c, 100 / 255.0, 50 / 255.0, 20 / 255.0, "RGB at 60 degrees");
  /* Clamped to [0, 1]. */
  {
    pbvr_splat_view vc = v;
    vc.ambient = 0.6f;
    vc.diffuse = 0.8f;
    colour_of(&vc, xyz, NULL, rgb, 3, facing, c);
    CHECK_BYTES(c, rgb, "clamped to 1");
    vc.ambient = -0.5f;
    vc.diffuse = 0.3f;
    colour_of(&vc, xyz, NULL, rgb, 3, facing, c); /* hit, black */
    CHECK_DBL(c[0] + c[1] + c[2], 0.0);
  }
  /* Shading off, or no normals: the plain colour. */
  {
    pbvr_splat_view vo = v;
    vo.shading = 0;
    colour_of(&vo, xyz, NULL, rgb, 3, at60, c);
    CHECK_BYTES(c, rgb, "shading off");
    colour_of(&v, xyz, NULL, rgb, 3, NULL, c);
    CHECK_BYTES(c, rgb, "no normals");
  }
  /* The normal matrix, row-major: (0, 1, 0) -> (0, 0, 1), (0, 0, 1) ->
   * (0, -1, 0). */
  {
    pbvr_splat_view vr = v;
    const double nm[9] = { 1, 0, 0, 0, 0, -1, 0, 1, 0 };
    memcpy(vr.normal_matrix, nm, sizeof nm);
    colour_of(&vr, xyz, NULL, NULL, 3, up, c);
    CHECK_NEAR3(c, 0.75, 0.75, 0.75, "rotated normal facing");
    colour_of(&vr, xyz, NULL, NULL, 3, facing, c);
    CHECK_NEAR3(c, 0.25, 0.25, 0.25, "rotated normal sideways");
  }
  /* Perspective: L towards the eye through MCVC (row-major, translation
   * (0, 0, -0.8)): the particle at model (0.6, 0, 0) is at (0.6, 0, -0.8)
   * in view coordinates, L = (-0.6, 0, 0.8). */
  {
    pbvr_splat_view vp = v;
    vp.parallel = 0;
    vp.mcvc[11] = -0.8;
    const float p[3] = { 0.6f, 0.0f, 0.0f };
    colour_of(&vp, p, NULL, NULL, 3, facing, c);
    CHECK_NEAR3(c, 0.65, 0.65, 0.65, "perspective, N = z");
    colour_of(&vp, p, NULL, NULL, 3, side_n, c);
    CHECK_NEAR3(c, 0.55, 0.55, 0.55, "perspective, N = x");
    /* Parallel with the same matrices: L = (0, 0, 1). */
    vp.parallel = 1;
    colour_of(&vp, p, NULL, NULL, 3, side_n, c);
    CHECK_NEAR3(c, 0.25, 0.25, 0.25, "parallel, N = x");
  }
}

/* ------------------------------------------------------------ 10. counts */

static void test_counts(void)
{
  enum { W = 32, H = 32, NA = 400, NC = 150 };
  pbvr_splat_view v;
  view_init(&v, W, H);
  test_rng rng = { 77u };
  float xa[3 * NA], xc[3 * NC];
  for (int i = 0; i < 3 * NA; i++)
    xa[i] = (float)test_range(&rng, -1.2, 1.2); /* some outside */
  for (int i = 0; i < 3 * NC; i++)
    xc[i] = (float)test_range(&rng, -1.2, 1.2);
  const int64_t oa[9] = { 0, 30, 30, 100, 180, 200, 290, 350, NA };
  const int64_t oc[6] = { 0, 10, 40, 70, 100, NC };
  pbvr_splat_block b[2] = {
    { .xyz = xa, .offsets = oa, .R = 8, .side_at_unit_w = 2.0f },
    { .xyz = xc, .offsets = oc, .R = 5, .side_at_unit_w = 1.5f },
  };
  img m = img_new(W, H), m5 = img_new(W, H);
  render(&m, &v, b, 1, 3, 2, NULL);
  CHECK_INT(m.particles, oa[3]);
  render(&m, &v, b, 1, 8, 2, NULL);
  CHECK_INT(m.particles, NA);
  render(&m, &v, b, 1, 1000, 2, NULL);
  CHECK_INT(m.particles, NA);
  render(&m, &v, b, 2, 3, 2, NULL);
  CHECK_INT(m.particles, oa[3] + oc[3]);
  /* Capped at the smaller R (5). */
  render(&m5, &v, b, 2, 5, 1, NULL);
  CHECK_INT(m5.particles, oa[5] + oc[5]);
  render(&m, &v, b, 2, 100, 3, NULL);
  CHECK_INT(m.particles, oa[5] + oc[5]);
  CHECK(same(&m, &m5));
  /* No passes: nothing, all zero. */
  render(&m, &v, b, 2, 0, 1, NULL);
  CHECK_INT(m.particles, 0);
  CHECK(is_zero(&m));
  render(&m, &v, b, 2, -3, 1, NULL);
  CHECK_INT(m.particles, 0);
  CHECK(is_zero(&m));
  /* particles may be NULL. */
  CHECK_INT(pbvr_splat(NULL, &v, b, 2, 5, 1, m.sum, m.depth, NULL), 0);
  m.particles = m5.particles;
  CHECK(same(&m, &m5));
  img_free(&m);
  img_free(&m5);
}

int main(void)
{
  pbvr_splat_workspace* ws = pbvr_splat_workspace_new();
  test_footprint(ws);
  pbvr_splat_workspace_free(ws);
  test_rounding();
  test_depth();
  test_scene();
  test_clipping();
  test_determinism();
  test_accumulation();
  test_lut();
  test_shading();
  test_counts();
  PBVR_TEST_END();
}

/* Ensemble averaging of PBVR particles on the CPU (pbvr_splat.h). */
#include "pbvr_splat.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

static inline uint32_t float_bits(float x)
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

static void free_image(pass_image* im)
{
  free(im->key);
  free(im->touched);
  free(im->sum);
  memset(im, 0, sizeof *im);
}

static int alloc_image(pass_image* im, size_t pixels)
{
  im->key = malloc(pixels * sizeof *im->key);
  im->touched = malloc((pixels + 1) * sizeof *im->touched); /* + 1: written past a miss */
  im->sum = calloc(pixels, sizeof *im->sum);
  if (!im->key || !im->touched || !im->sum)
    return -1;
  for (size_t p = 0; p < pixels; p++)
    im->key[p] = CLEARED;
  return 0;
}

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
  const float* lut;  /* 3 floats an entry */
  int lut_size;
  float lut_lo, lut_scale;
  int lut_log;
} frame;

/* The particle's colour (the vertex shader's, before 16-bit packing). */
static inline uint64_t shade(const frame* f, const pbvr_splat_block* b, int64_t i)
{
  float c[3] = { 1.0f, 1.0f, 1.0f };
  if (b->scalar && f->lut)
  {
    float s = b->scalar[i];
    if (f->lut_log)
      s = log10f(s > 1e-38f ? s : 1e-38f);
    float t = (s - f->lut_lo) * f->lut_scale;
    /* The entries sit at the middles of lut_size equal steps; clamped to
     * the end entries as the texture's lookup is. */
    float u = t * (float)f->lut_size - 0.5f;
    if (!(u > 0.0f))
      u = 0.0f;
    if (u > (float)(f->lut_size - 1))
      u = (float)(f->lut_size - 1);
    int k = (int)u;
    if (k > f->lut_size - 2)
      k = f->lut_size - 2;
    if (k < 0)
      k = 0;
    const float a = u - (float)k;
    const float* e = f->lut + 3 * k;
    const float* e1 = f->lut_size > 1 ? e + 3 : e;
    for (int j = 0; j < 3; j++)
      c[j] = e[j] + a * (e1[j] - e[j]);
  }
  else if (b->rgb)
  {
    const unsigned char* q = b->rgb + (int64_t)b->rgb_components * i;
    for (int j = 0; j < 3; j++)
      c[j] = q[j] * (1.0f / 255.0f);
  }
  if (f->shading && b->normal)
  {
    const float* n = b->normal + 3 * i;
    const float* N = f->nm;
    float nv[3];
    for (int j = 0; j < 3; j++)
      nv[j] = N[3 * j] * n[0] + N[3 * j + 1] * n[1] + N[3 * j + 2] * n[2];
    float len = sqrtf(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
    float lambert = 1.0f;
    if (len > 0.0f)
    {
      float L[3] = { 0.0f, 0.0f, 1.0f };
      if (!f->parallel)
      {
        const float* p = b->xyz + 3 * i;
        const float* V = f->v;
        for (int j = 0; j < 3; j++)
          L[j] = -(V[4 * j] * p[0] + V[4 * j + 1] * p[1] + V[4 * j + 2] * p[2] + V[4 * j + 3]);
        float ll = sqrtf(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
        if (ll > 0.0f)
          for (int j = 0; j < 3; j++)
            L[j] /= ll;
      }
      lambert = fabsf((nv[0] * L[0] + nv[1] * L[1] + nv[2] * L[2]) / len);
    }
    float k = f->ambient + f->diffuse * lambert;
    k = k < 0.0f ? 0.0f : (k > 1.0f ? 1.0f : k);
    for (int j = 0; j < 3; j++)
      c[j] *= k;
  }
  uint64_t packed = 0;
  for (int j = 0; j < 3; j++)
  {
    float x = c[j] < 0.0f ? 0.0f : (c[j] > 1.0f ? 1.0f : c[j]);
    packed |= (uint64_t)(uint32_t)(x * COLOR_ONE + 0.5f) << (16 * j);
  }
  return packed;
}

/* Projects particles first .. first + m - 1 (m <= BATCH) of block b: the
 * square's side n (0: not drawn: outside the clip volume or rounded to
 * nothing) and the pixels its square covers within the image. Batches keep
 * the projection's arithmetic apart from the scattered writes. */
#define BATCH 64
typedef struct batch
{
  int n[BATCH];
  int x0[BATCH], y0[BATCH], x1[BATCH], y1[BATCH]; /* the square within the image */
  float z[BATCH];
} batch;

/* Four lanes of GCC's and Clang's vector extensions (SSE2 on x86-64). */
typedef float v4f __attribute__((vector_size(16)));
typedef int32_t v4i __attribute__((vector_size(16)));
typedef uint32_t v4u __attribute__((vector_size(16)));

static inline v4f select_f(v4i mask, v4f a, v4f b)
{
  v4i ia, ib;
  memcpy(&ia, &a, sizeof ia);
  memcpy(&ib, &b, sizeof ib);
  const v4i r = (mask & ia) | (~mask & ib);
  v4f out;
  memcpy(&out, &r, sizeof out);
  return out;
}

static inline v4i select_i(v4i mask, v4i a, v4i b)
{
  return (mask & a) | (~mask & b);
}

/* lowbias32, as the vertex shader's mix32, four at a time. */
static inline v4u mix32_4(v4u h)
{
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}

float pbvr_splat_uniform(const float xyz[3], int seed)
{
  const v4u s = { (uint32_t)seed * 0x9E3779B9u, 0, 0, 0 };
  const v4u b[3] = { { float_bits(xyz[0]), 0, 0, 0 }, { float_bits(xyz[1]), 0, 0, 0 },
    { float_bits(xyz[2]), 0, 0, 0 } };
  const v4u h = mix32_4(b[0] ^ mix32_4(b[1] ^ mix32_4(b[2] ^ s)));
  return (float)(int32_t)(h[0] >> 8) * (1.0f / 16777216.0f);
}

/* The first pixel column (or row) of squares of n pixels centred at the
 * window coordinates c, as Mesa's rasterisers cover them: c snapped to
 * 1/256 of a pixel, then the pixels whose centres lie in [c - n/2, c + n/2)
 * (a centre on the upper edge is not covered): the first is ceil(c - n/2 - 1/2)
 * in units of 1/256 (c * 256 rounded to the nearest integer, ties to even,
 * by adding and subtracting 1.5 · 2^23, exact for |c| < 2^13; the ceiling
 * by an arithmetic shift). OpenGL's rule
 * for points, floor(c - n/2 + 1/2), differs from it only where
 * c - n/2 + 1/2 is within 1/512 of an integer. */
static inline v4i first_pixel_4(v4f c, v4i n)
{
  const v4f snapped = (c * 256.0f + 12582912.0f) - 12582912.0f; /* rounded, ties to even */
  const v4i C = __builtin_convertvector(snapped, v4i) - 128 * (n + 1);
  return ((C + 255 + (1 << 20)) >> 8) - (1 << 12);
}

static void project(const frame* f, const pbvr_splat_block* b, int64_t first, int m,
  batch* restrict out)
{
  const float* M = f->m;
  const float side = b->side_at_unit_w, half_w = f->half_w, half_h = f->half_h;
  const float* xyz = b->xyz + 3 * first;
  const v4u seed = { f->seed_mix, f->seed_mix, f->seed_mix, f->seed_mix };
  const v4i max_side = { f->max_side, f->max_side, f->max_side, f->max_side };
  const v4i zero = { 0, 0, 0, 0 }, W = { f->w, f->w, f->w, f->w }, H = { f->h, f->h, f->h, f->h };
  const v4f one = { 1.0f, 1.0f, 1.0f, 1.0f }, cap = { 65536.0f, 65536.0f, 65536.0f, 65536.0f };
  for (int k = 0; k < m; k += 4)
  {
    /* Lanes past m repeat the last particle; they are not stored. */
    float p[12];
    for (int l = 0; l < 4; l++)
      memcpy(p + 3 * l, xyz + 3 * (k + l < m ? k + l : m - 1), 3 * sizeof(float));
    const v4f x = { p[0], p[3], p[6], p[9] }, y = { p[1], p[4], p[7], p[10] },
              z = { p[2], p[5], p[8], p[11] };
    const v4f cw = M[12] * x + M[13] * y + M[14] * z + M[15];
    const v4f cx = M[0] * x + M[1] * y + M[2] * z + M[3];
    const v4f cy = M[4] * x + M[5] * y + M[6] * z + M[7];
    const v4f cz = M[8] * x + M[9] * y + M[10] * z + M[11];
    const v4i inside = (cw > 0.0f) & (cx >= -cw) & (cx <= cw) & (cy >= -cw) & (cy <= cw) &
      (cz >= -cw) & (cz <= cw);
    const v4f w = select_f(inside, cw, one);
    v4f s = side / w;
    s = select_f(s < cap, s, cap);
    const v4i si = __builtin_convertvector(s, v4i); /* floor: s >= 0 */
    const v4f fl = __builtin_convertvector(si, v4f);
    const v4f up = (s * s - fl * fl) / (2.0f * fl + 1.0f);
    v4u bx, by, bz;
    memcpy(&bx, &x, sizeof bx);
    memcpy(&by, &y, sizeof by);
    memcpy(&bz, &z, sizeof bz);
    const v4u h = mix32_4(bx ^ mix32_4(by ^ mix32_4(bz ^ seed)));
    const v4f u = __builtin_convertvector((v4i)(h >> 8), v4f) * (1.0f / 16777216.0f);
    v4i n = si + ((u < up) & 1);
    n = select_i(n < max_side, n, max_side);
    n = inside & n;
    const v4f inv = 1.0f / w;
    v4i x0 = first_pixel_4((cx * inv + 1.0f) * half_w, n);
    v4i y0 = first_pixel_4((cy * inv + 1.0f) * half_h, n);
    v4i x1 = x0 + n, y1 = y0 + n;
    x0 = select_i(x0 < zero, zero, x0);
    y0 = select_i(y0 < zero, zero, y0);
    x1 = select_i(x1 > W, W, x1);
    y1 = select_i(y1 > H, H, y1);
    const v4f zw = cz * inv * 0.5f + 0.5f;
    const int lanes = m - k < 4 ? m - k : 4;
    for (int l = 0; l < lanes; l++)
    {
      out->n[k + l] = n[l];
      out->x0[k + l] = x0[l];
      out->y0[k + l] = y0[l];
      out->x1[k + l] = x1[l];
      out->y1[k + l] = y1[l];
      out->z[k + l] = zw[l];
    }
  }
}

/* Draws the particles first .. last - 1 of block b into the pass image,
 * their ordinals from `ordinal`; returns the number of pixels touched so
 * far. */
static int64_t draw(const frame* f, const pbvr_splat_block* b, int64_t first, int64_t last,
  uint32_t ordinal, pass_image* im, int64_t touched)
{
  uint64_t* key = im->key;
  const float* scene = f->scene;
  batch bt;
  for (int64_t base = first; base < last; base += BATCH)
  {
    const int m = last - base < BATCH ? (int)(last - base) : BATCH;
    project(f, b, base, m, &bt);
    for (int k = 0; k < m; k++)
    {
      if (bt.n[k] < 1)
        continue;
      const float zw = bt.z[k];
      const uint64_t kz = ((uint64_t)float_bits(zw) << 32) | (ordinal + (uint32_t)(base - first + k));
      const int x0 = bt.x0[k], y0 = bt.y0[k], x1 = bt.x1[k], y1 = bt.y1[k];
      if (x1 - x0 == 1 && y1 - y0 == 1 && !scene)
      {
        /* The common square of one pixel, without branches. */
        const int q = y0 * f->w + x0;
        const uint64_t old = key[q];
        const int win = kz < old;
        im->touched[touched] = q;
        touched += win & (old == CLEARED);
        key[q] = win ? kz : old;
        continue;
      }
      for (int py = y0; py < y1; py++)
      {
        const int row = py * f->w;
        for (int q = row + x0; q < row + x1; q++)
        {
          const uint64_t old = key[q];
          const int win = (kz < old) & (!scene || zw < scene[q]);
          im->touched[touched] = q;
          touched += win & (old == CLEARED);
          key[q] = win ? kz : old;
        }
      }
    }
  }
  return touched;
}

/* Adds the pass (the particles of blocks[..].offsets[r] ..) to the sums, or
 * with `out` writes its kept pixels there (touched of them) instead, and
 * clears what it drew. */
static void add_pass(const frame* f, const pbvr_splat_block* blocks, int nblocks, int r,
  pass_image* im, int64_t touched, pbvr_splat_hit* out)
{
  for (int64_t t = 0; t < touched; t++)
  {
    /* The winners' pixels and arrays a few steps ahead: they are scattered
     * (the draw phase read only the positions), and the loop would
     * otherwise wait on each. */
    if (t + 16 < touched)
    {
      __builtin_prefetch(im->sum + im->touched[t + 16], 1);
      __builtin_prefetch(im->key + im->touched[t + 16], 1);
    }
    if (t + 8 < touched && nblocks == 1)
    {
      const int64_t ahead = blocks[0].offsets[r] + (uint32_t)im->key[im->touched[t + 8]];
      if (blocks[0].scalar)
        __builtin_prefetch(blocks[0].scalar + ahead, 0);
      if (blocks[0].rgb)
        __builtin_prefetch(blocks[0].rgb + (int64_t)blocks[0].rgb_components * ahead, 0);
      if (blocks[0].normal)
        __builtin_prefetch(blocks[0].normal + 3 * ahead, 0);
    }
    const int32_t q = im->touched[t];
    const uint64_t k = im->key[q];
    int64_t i = (int64_t)(uint32_t)k;
    int j = 0;
    while (j + 1 < nblocks && i >= blocks[j].offsets[r + 1] - blocks[j].offsets[r])
    {
      i -= blocks[j].offsets[r + 1] - blocks[j].offsets[r];
      j++;
    }
    const uint64_t c = shade(f, &blocks[j], blocks[j].offsets[r] + i);
    im->key[q] = CLEARED;
    if (out)
    {
      pbvr_splat_hit* h = out + t;
      h->pixel = (uint32_t)q;
      h->depth = (uint32_t)(k >> 32);
      for (int e = 0; e < 3; e++)
        h->rgb[e] = (uint16_t)((c >> (16 * e)) & 0xFFFF);
      h->pass = (uint16_t)r;
      continue;
    }
    struct sums* s = im->sum + q;
    s->rgb[0] += (uint32_t)(c & 0xFFFF);
    s->rgb[1] += (uint32_t)((c >> 16) & 0xFFFF);
    s->rgb[2] += (uint32_t)((c >> 32) & 0xFFFF);
    s->hits += 1;
    float z;
    const uint32_t zb = (uint32_t)(k >> 32);
    memcpy(&z, &zb, sizeof z);
    s->depth += (uint64_t)((double)z * DEPTH_ONE);
  }
}

static void set_frame(frame* f, const pbvr_splat_view* view, float* lut)
{
  for (int k = 0; k < 16; k++)
  {
    f->m[k] = (float)view->mcdc[k];
    f->v[k] = (float)view->mcvc[k];
  }
  for (int k = 0; k < 9; k++)
    f->nm[k] = (float)view->normal_matrix[k];
  f->w = view->width;
  f->h = view->height;
  f->half_w = 0.5f * (float)view->width;
  f->half_h = 0.5f * (float)view->height;
  f->max_side = view->max_side > 0 ? view->max_side : 1;
  f->seed_mix = (uint32_t)view->seed * 0x9E3779B9u;
  f->parallel = view->parallel;
  f->shading = view->shading;
  f->ambient = view->ambient;
  f->diffuse = view->diffuse;
  f->scene = view->scene_depth;
  f->lut = lut;
  f->lut_size = view->lut_size;
  f->lut_log = view->lut_log;
  f->lut_lo = (float)view->lut_range[0];
  const double span = view->lut_range[1] - view->lut_range[0];
  f->lut_scale = span > 0.0 ? (float)(1.0 / span) : 0.0f;
}

struct pbvr_splat_workspace
{
  pass_image* images;
  int count;     /* images allocated */
  size_t pixels; /* their size; their sums are zero between calls */
};

pbvr_splat_workspace* pbvr_splat_workspace_new(void)
{
  return calloc(1, sizeof(pbvr_splat_workspace));
}

void pbvr_splat_workspace_free(pbvr_splat_workspace* ws)
{
  if (!ws)
    return;
  for (int t = 0; t < ws->count; t++)
    free_image(&ws->images[t]);
  free(ws->images);
  free(ws);
}

/* T images of `pixels`, with zero sums and cleared keys. */
static int reserve(pbvr_splat_workspace* ws, int T, size_t pixels)
{
  if (ws->pixels != pixels)
  {
    for (int t = 0; t < ws->count; t++)
      free_image(&ws->images[t]);
    free(ws->images);
    ws->images = NULL;
    ws->count = 0;
    ws->pixels = pixels;
  }
  if (T <= ws->count)
    return 0;
  pass_image* more = realloc(ws->images, (size_t)T * sizeof *more);
  if (!more)
    return -1;
  ws->images = more;
  for (int t = ws->count; t < T; t++)
  {
    memset(&more[t], 0, sizeof more[t]);
    if (alloc_image(&more[t], pixels) != 0)
    {
      free_image(&more[t]);
      return -1;
    }
    ws->count = t + 1;
  }
  return 0;
}

/* What a call draws with: the workspace (the caller's or its own), the
 * table in float, the threads, the view in float. */
typedef struct call
{
  pbvr_splat_workspace* ws;
  int own_ws;
  float* lut;
  int T;
  size_t pixels;
  frame f;
} call;

static void end_call(call* c)
{
  free(c->lut);
  if (c->own_ws)
    pbvr_splat_workspace_free(c->ws);
}

static int begin_call(call* c, pbvr_splat_workspace* workspace, const pbvr_splat_view* view,
  int threads)
{
  memset(c, 0, sizeof *c);
  c->pixels = (size_t)view->width * (size_t)view->height;
  c->ws = workspace ? workspace : pbvr_splat_workspace_new();
  c->own_ws = !workspace;
  int failed = c->ws == NULL;
  if (!failed && view->lut && view->lut_size > 0)
  {
    c->lut = malloc(3 * (size_t)view->lut_size * sizeof *c->lut);
    failed = c->lut == NULL;
    for (int k = 0; c->lut && k < view->lut_size; k++)
      for (int j = 0; j < 3; j++)
        c->lut[3 * k + j] = view->lut[4 * k + j] * (1.0f / 255.0f);
  }
  /* Each thread's images take PIXEL_BYTES a pixel (36: 300 MB for a
   * 3840 x 2160 frame): the threads are capped to IMAGE_MEMORY together,
   * and fewer are tried when memory runs out. The frame is the same. */
  const size_t PIXEL_BYTES = sizeof(uint64_t) + sizeof(int32_t) + sizeof(struct sums);
  const size_t IMAGE_MEMORY = (size_t)1 << 30;
  int T = threads > 0 ? threads : omp_get_max_threads();
  const size_t cap = IMAGE_MEMORY / (c->pixels * PIXEL_BYTES);
  if ((size_t)T > cap)
    T = cap > 0 ? (int)cap : 1;
  while (!failed && T > 1 && reserve(c->ws, T, c->pixels) != 0)
    T /= 2;
  failed = failed || reserve(c->ws, T, c->pixels) != 0;
  c->T = T;
  if (failed)
  {
    end_call(c);
    return -1;
  }
  set_frame(&c->f, view, c->lut);
  /* No scene depth test where nothing opaque was drawn (all 1). */
  if (c->f.scene)
  {
    int any = 0;
    for (size_t q = 0; q < c->pixels && !any; q++)
      any = c->f.scene[q] < 1.0f;
    if (!any)
      c->f.scene = NULL;
  }
  return 0;
}

/* The kept pixels of one pass, or the sums: where add_pass puts a pass.
 * With hits, pass r's touched pixels go to a new array hits[r - first]
 * (counts[r - first] of them; NULL and 0 when it kept none or memory ran
 * out, then *failed is set). */
typedef struct sink
{
  int first;
  pbvr_splat_hit** hits;
  int64_t* counts;
  int failed;
} sink;

static void finish_pass(const frame* f, const pbvr_splat_block* blocks, int nblocks, int r,
  pass_image* im, int64_t touched, sink* out)
{
  pbvr_splat_hit* h = NULL;
  if (out)
  {
    h = touched > 0 ? malloc((size_t)touched * sizeof *h) : NULL;
    if (touched > 0 && !h)
    {
      out->failed = 1;
      for (int64_t t = 0; t < touched; t++)
        im->key[im->touched[t]] = CLEARED;
      return;
    }
    out->hits[r - out->first] = h;
    out->counts[r - out->first] = touched;
    if (!h)
      return;
  }
  add_pass(f, blocks, nblocks, r, im, touched, h);
}

/* Draws passes first .. first + count - 1 into the sums or into `out`;
 * returns the particles drawn. */
static int64_t draw_passes(call* c, const pbvr_splat_block* blocks, int nblocks, int first,
  int count, sink* out)
{
  const frame* f = &c->f;
  pbvr_splat_workspace* ws = c->ws;
  int T = c->T;
  int64_t drawn = 0;
  if (count >= T)
  {
    /* A pass a thread, each into its own image. */
#pragma omp parallel num_threads(T) reduction(+ : drawn)
    {
      pass_image* im = &ws->images[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 1)
      for (int r = first; r < first + count; r++)
      {
        int64_t touched = 0;
        uint32_t ordinal = 0;
        for (int j = 0; j < nblocks; j++)
        {
          const pbvr_splat_block* b = &blocks[j];
          touched = draw(f, b, b->offsets[r], b->offsets[r + 1], ordinal, im, touched);
          ordinal += (uint32_t)(b->offsets[r + 1] - b->offsets[r]);
          drawn += b->offsets[r + 1] - b->offsets[r];
        }
        finish_pass(f, blocks, nblocks, r, im, touched, out);
      }
    }
    return drawn;
  }
  /* Fewer passes than threads (R = 1 above all): every thread draws a
   * share of each pass into its own image, and the images are merged
   * by their keys, the smallest (the nearest, then the first drawn)
   * winning: the picture of the whole pass, whatever the shares. */
  int64_t share[64];
  T = T < 64 ? T : 64;
  for (int r = first; r < first + count; r++)
  {
#pragma omp parallel num_threads(T) reduction(+ : drawn)
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      pass_image* im = &ws->images[t];
      int64_t touched = 0;
      uint32_t ordinal = 0;
      for (int j = 0; j < nblocks; j++)
      {
        const pbvr_splat_block* b = &blocks[j];
        const int64_t n = b->offsets[r + 1] - b->offsets[r];
        const int64_t lo = b->offsets[r] + n * t / nt, hi = b->offsets[r] + n * (t + 1) / nt;
        touched = draw(f, b, lo, hi, ordinal + (uint32_t)(lo - b->offsets[r]), im, touched);
        ordinal += (uint32_t)n;
        drawn += hi - lo;
      }
      share[t] = touched;
      if (t == 0)
        for (int u = nt; u < T; u++)
          share[u] = 0;
    }
    pass_image* head = &ws->images[0];
    for (int t = 1; t < T; t++)
    {
      pass_image* im = &ws->images[t];
      for (int64_t k = 0; k < share[t]; k++)
      {
        const int32_t q = im->touched[k];
        const uint64_t key = im->key[q];
        im->key[q] = CLEARED;
        if (key < head->key[q])
        {
          if (head->key[q] == CLEARED)
            head->touched[share[0]++] = q;
          head->key[q] = key;
        }
      }
    }
    finish_pass(f, blocks, nblocks, r, head, share[0], out);
  }
  return drawn;
}

/* The passes a call can draw: at most every block's R. */
static int drawable(const pbvr_splat_block* blocks, int nblocks, int passes)
{
  for (int j = 0; j < nblocks; j++)
    passes = passes < blocks[j].R ? passes : blocks[j].R;
  return passes;
}

void pbvr_splat_to_float(const uint64_t s[5], float* sum4, float* depth)
{
  for (int j = 0; j < 3; j++)
    sum4[j] = (float)((double)s[j] / COLOR_ONE);
  sum4[3] = (float)s[3];
  *depth = (float)((double)s[4] / DEPTH_ONE);
}

uint64_t pbvr_splat_depth_units(uint32_t depth_bits)
{
  float z;
  memcpy(&z, &depth_bits, sizeof z);
  return (uint64_t)((double)z * DEPTH_ONE);
}

int pbvr_splat(pbvr_splat_workspace* workspace, const pbvr_splat_view* view,
  const pbvr_splat_block* blocks, int nblocks, int passes, int threads, float* sum,
  float* depth_sum, int64_t* particles)
{
  const size_t pixels = (size_t)view->width * (size_t)view->height;
  memset(sum, 0, 4 * pixels * sizeof *sum);
  memset(depth_sum, 0, pixels * sizeof *depth_sum);
  if (particles)
    *particles = 0;
  passes = drawable(blocks, nblocks, passes);
  if (pixels == 0 || passes < 1)
    return 0;
  call c;
  if (begin_call(&c, workspace, view, threads) != 0)
    return -1;
  const int64_t drawn = draw_passes(&c, blocks, nblocks, 0, passes, NULL);
  if (particles)
    *particles = drawn;

  /* The threads' integer sums, in any order (they are exact), zeroed for
   * the next call. */
  const int64_t P = (int64_t)pixels;
  pass_image* images = c.ws->images;
  const int T = c.T;
#pragma omp parallel for num_threads(T) schedule(static)
  for (int64_t q = 0; q < P; q++)
  {
    uint64_t s5[5] = { 0, 0, 0, 0, 0 };
    for (int t = 0; t < T; t++)
    {
      struct sums* s = images[t].sum + q;
      for (int j = 0; j < 3; j++)
        s5[j] += s->rgb[j];
      s5[3] += s->hits;
      s5[4] += s->depth;
      memset(s, 0, sizeof *s);
    }
    pbvr_splat_to_float(s5, sum + 4 * q, depth_sum + q);
  }
  end_call(&c);
  return 0;
}

int pbvr_splat_hits(pbvr_splat_workspace* workspace, const pbvr_splat_view* view,
  const pbvr_splat_block* blocks, int nblocks, int first, int count, int threads,
  pbvr_splat_hit** hits, int64_t* nhits, int64_t* particles)
{
  *hits = NULL;
  *nhits = 0;
  if (particles)
    *particles = 0;
  const size_t pixels = (size_t)view->width * (size_t)view->height;
  count = drawable(blocks, nblocks, first + count) - first;
  if (pixels == 0 || count < 1)
    return 0;
  if (pixels > UINT32_MAX || first + count > 65536)
    return -1;
  call c;
  if (begin_call(&c, workspace, view, threads) != 0)
    return -1;
  sink out = { first, calloc((size_t)count, sizeof(pbvr_splat_hit*)),
    calloc((size_t)count, sizeof(int64_t)), 0 };
  int failed = !out.hits || !out.counts;
  if (!failed)
  {
    const int64_t drawn = draw_passes(&c, blocks, nblocks, first, count, &out);
    if (particles)
      *particles = drawn;
    failed = out.failed;
  }
  /* The passes' hits, one after the other in pass order. */
  int64_t n = 0;
  for (int k = 0; !failed && k < count; k++)
    n += out.counts[k];
  pbvr_splat_hit* all = !failed && n > 0 ? malloc((size_t)n * sizeof *all) : NULL;
  failed = failed || (n > 0 && !all);
  int64_t at = 0;
  for (int k = 0; out.hits && k < count; k++)
  {
    if (!failed && out.hits[k])
      memcpy(all + at, out.hits[k], (size_t)out.counts[k] * sizeof *all);
    at += out.counts ? out.counts[k] : 0;
    free(out.hits[k]);
  }
  free(out.hits);
  free(out.counts);
  end_call(&c);
  if (failed)
  {
    free(all);
    return -1;
  }
  *hits = all;
  *nhits = n;
  return 0;
}

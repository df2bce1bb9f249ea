/* Ensemble averaging of PBVR particles on the CPU (pbvr_splat.h): the
 * calls. A call sets up the view in float and the table, the workspace of
 * the threads' pass images (capped by memory), and shares the passes out
 * among the threads (a pass a thread, or with fewer passes than threads
 * each pass in shares merged by key); what a thread does with a pass is in
 * the other files of pbvr_splat (pbvr_splat_internal.h lists them). */
#include "pbvr_splat_internal.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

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
  f->open = view->open;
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
    pbvr_splat_free_image(&ws->images[t]);
  free(ws->images);
  free(ws);
}

/* T images of `pixels`, with zero sums and cleared keys. */
static int reserve(pbvr_splat_workspace* ws, int T, size_t pixels)
{
  if (ws->pixels != pixels)
  {
    for (int t = 0; t < ws->count; t++)
      pbvr_splat_free_image(&ws->images[t]);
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
    if (pbvr_splat_alloc_image(&more[t], pixels) != 0)
    {
      pbvr_splat_free_image(&more[t]);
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
          touched = pbvr_splat_draw(f, b, b->offsets[r], b->offsets[r + 1], ordinal, im, touched);
          ordinal += (uint32_t)(b->offsets[r + 1] - b->offsets[r]);
          drawn += b->offsets[r + 1] - b->offsets[r];
        }
        pbvr_splat_finish_pass(f, blocks, nblocks, r, im, touched, out);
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
        touched = pbvr_splat_draw(f, b, lo, hi, ordinal + (uint32_t)(lo - b->offsets[r]), im, touched);
        ordinal += (uint32_t)n;
        drawn += hi - lo;
      }
      share[t] = touched;
      if (t == 0)
        for (int u = nt; u < T; u++)
          share[u] = 0;
    }
    pbvr_splat_merge(ws->images, T, share);
    pbvr_splat_finish_pass(f, blocks, nblocks, r, &ws->images[0], share[0], out);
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
  pbvr_splat_collect(c.ws->images, c.T, pixels, sum, depth_sum);
  end_call(&c);
  return 0;
}

int pbvr_splat_accumulate(pbvr_splat_workspace* workspace, const pbvr_splat_view* view,
  const pbvr_splat_block* blocks, int nblocks, int first, int count, int threads, uint64_t* exact,
  int64_t* particles)
{
  const size_t pixels = (size_t)view->width * (size_t)view->height;
  if (particles)
    *particles = 0;
  count = drawable(blocks, nblocks, first + count) - first;
  if (pixels == 0 || count < 1)
    return 0;
  call c;
  if (begin_call(&c, workspace, view, threads) != 0)
    return -1;
  const int64_t drawn = draw_passes(&c, blocks, nblocks, first, count, NULL);
  if (particles)
    *particles = drawn;
  pbvr_splat_collect_exact(c.ws->images, c.T, pixels, exact);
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

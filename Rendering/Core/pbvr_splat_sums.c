/* The pass sums: the pixels a pass kept, each shaded once (its particle
 * found from the key's drawing order), added to the thread's integer sums
 * of colour, hits and depth, or returned as hits for compositing; and the
 * threads' sums added up into the float images the mapper uploads. The
 * sums are exact integers, so their order does not matter. */
#include "pbvr_splat_shade.h"

#include <stdlib.h>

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
    const uint64_t grey = (c & 0xFFFF) + ((c >> 16) & 0xFFFF) + ((c >> 32) & 0xFFFF);
    s->grey2 += grey * grey;
    float z;
    const uint32_t zb = (uint32_t)(k >> 32);
    memcpy(&z, &zb, sizeof z);
    s->depth += (uint64_t)((double)z * DEPTH_ONE);
  }
}

/* Pass r's kept pixels (touched of them) into the sums, or with `out`
 * into a new array of hits (the sink: pbvr_splat_internal.h); its pixels
 * are cleared either way. */
void pbvr_splat_finish_pass(const frame* f, const pbvr_splat_block* blocks, int nblocks, int r,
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

/* Pixel q of the T threads' integer sums added to e (PBVR_SPLAT_EXACT),
 * in any order (they are exact), and zeroed for the next call. */
static void add_thread_sums(pass_image* images, int T, int64_t q, uint64_t* e)
{
  for (int t = 0; t < T; t++)
  {
    struct sums* s = images[t].sum + q;
    for (int j = 0; j < 3; j++)
      e[j] += s->rgb[j];
    e[3] += s->hits;
    e[4] += s->depth;
    e[5] += s->grey2;
    memset(s, 0, sizeof *s);
  }
}

/* The threads' integer sums into sum and depth_sum, zeroed for the next
 * call. */
void pbvr_splat_collect(pass_image* images, int T, size_t pixels, float* sum, float* depth_sum)
{
  const int64_t P = (int64_t)pixels;
#pragma omp parallel for num_threads(T) schedule(static)
  for (int64_t q = 0; q < P; q++)
  {
    uint64_t e[PBVR_SPLAT_EXACT] = { 0, 0, 0, 0, 0, 0 };
    add_thread_sums(images, T, q, e);
    pbvr_splat_to_float(e, sum + 4 * q, depth_sum + q);
  }
}

/* The threads' integer sums added to the caller's exact sums, zeroed for
 * the next call. */
void pbvr_splat_collect_exact(pass_image* images, int T, size_t pixels, uint64_t* exact)
{
  const int64_t P = (int64_t)pixels;
#pragma omp parallel for num_threads(T) schedule(static)
  for (int64_t q = 0; q < P; q++)
    add_thread_sums(images, T, q, exact + PBVR_SPLAT_EXACT * q);
}

void pbvr_splat_exact_to_float(const uint64_t* exact, size_t pixels, float* sum, float* depth_sum)
{
  for (size_t q = 0; q < pixels; q++)
    pbvr_splat_to_float(exact + PBVR_SPLAT_EXACT * q, sum + 4 * q, depth_sum + q);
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

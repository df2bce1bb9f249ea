/* Per-pass depth compositing of several ranks' pass images (pbvr_composite.h). */
#include "pbvr_composite.h"

#include <stdlib.h>
#include <string.h>

int64_t pbvr_band_start(int b, int64_t pixels, int bands)
{
  return ((int64_t)b * pixels + bands - 1) / bands;
}

void pbvr_hits_by_band(const pbvr_splat_hit* hits, int64_t n, int64_t pixels, int bands,
  pbvr_splat_hit* sorted, int64_t* counts)
{
  memset(counts, 0, (size_t)bands * sizeof *counts);
  for (int64_t i = 0; i < n; i++)
    counts[(int64_t)hits[i].pixel * bands / pixels]++;
  int64_t* at = malloc((size_t)bands * sizeof *at);
  if (!at)
  {
    /* No room for the cursors: a pass over the hits per band. */
    int64_t k = 0;
    for (int b = 0; b < bands; b++)
      for (int64_t i = 0; i < n; i++)
        if ((int64_t)hits[i].pixel * bands / pixels == b)
          sorted[k++] = hits[i];
    return;
  }
  int64_t total = 0;
  for (int b = 0; b < bands; b++)
  {
    at[b] = total;
    total += counts[b];
  }
  for (int64_t i = 0; i < n; i++)
    sorted[at[(int64_t)hits[i].pixel * bands / pixels]++] = hits[i];
  free(at);
}

#define CLEARED UINT64_MAX

struct pbvr_composite
{
  int64_t lo, hi;
  uint64_t* key;     /* the pass's nearest: depth bits above the rank; CLEARED */
  uint64_t* rgb;     /* its colour, three 16-bit words */
  int32_t* touched;  /* the pixels the pass hit (from lo) */
  uint64_t* sum;     /* PBVR_SPLAT_EXACT a pixel (pbvr_splat.h) */
};

pbvr_composite* pbvr_composite_new(int64_t lo, int64_t hi)
{
  pbvr_composite* c = calloc(1, sizeof *c);
  if (!c)
    return NULL;
  const size_t n = hi > lo ? (size_t)(hi - lo) : 0;
  c->lo = lo;
  c->hi = hi > lo ? hi : lo;
  c->key = malloc((n + 1) * sizeof *c->key);
  c->rgb = malloc((n + 1) * sizeof *c->rgb);
  c->touched = malloc((n + 1) * sizeof *c->touched);
  c->sum = calloc(PBVR_SPLAT_EXACT * n + 1, sizeof *c->sum);
  if (!c->key || !c->rgb || !c->touched || !c->sum)
  {
    pbvr_composite_free(c);
    return NULL;
  }
  for (size_t p = 0; p < n; p++)
    c->key[p] = CLEARED;
  return c;
}

void pbvr_composite_free(pbvr_composite* c)
{
  if (!c)
    return;
  free(c->key);
  free(c->rgb);
  free(c->touched);
  free(c->sum);
  free(c);
}

int64_t pbvr_composite_bytes(const pbvr_composite* c)
{
  return (c->hi - c->lo) * (int64_t)(2 * sizeof(uint64_t) + sizeof(int32_t) + PBVR_SPLAT_EXACT * sizeof(uint64_t));
}

/* Adds the pass the keys hold to the sums and clears them. */
static void end_pass(pbvr_composite* c, int64_t touched)
{
  for (int64_t t = 0; t < touched; t++)
  {
    const int32_t p = c->touched[t];
    const uint64_t k = c->key[p], rgb = c->rgb[p];
    uint64_t* s = c->sum + PBVR_SPLAT_EXACT * (int64_t)p;
    uint64_t grey = 0;
    for (int j = 0; j < 3; j++)
    {
      s[j] += (rgb >> (16 * j)) & 0xFFFF;
      grey += (rgb >> (16 * j)) & 0xFFFF;
    }
    s[3] += 1;
    s[4] += pbvr_splat_depth_units((uint32_t)(k >> 32));
    s[5] += grey * grey;
    c->key[p] = CLEARED;
  }
}

void pbvr_composite_add(pbvr_composite* c, const pbvr_splat_hit* const* hits, const int64_t* n,
  int ranks)
{
  int64_t* at = calloc((size_t)ranks, sizeof *at);
  if (!at)
    return;
  for (;;)
  {
    /* The next pass: the lowest one left in any list. */
    int pass = -1;
    for (int k = 0; k < ranks; k++)
      if (at[k] < n[k] && (pass < 0 || hits[k][at[k]].pass < pass))
        pass = hits[k][at[k]].pass;
    if (pass < 0)
      break;
    int64_t touched = 0;
    for (int k = 0; k < ranks; k++)
    {
      const pbvr_splat_hit* h = hits[k];
      for (int64_t i = at[k]; i < n[k] && h[i].pass == pass; i++, at[k]++)
      {
        const int32_t p = (int32_t)((int64_t)h[i].pixel - c->lo);
        const uint64_t key = ((uint64_t)h[i].depth << 32) | (uint32_t)k;
        const uint64_t old = c->key[p];
        if (key < old)
        {
          if (old == CLEARED)
            c->touched[touched++] = p;
          c->key[p] = key;
          c->rgb[p] = (uint64_t)h[i].rgb[0] | ((uint64_t)h[i].rgb[1] << 16) |
            ((uint64_t)h[i].rgb[2] << 32);
        }
      }
    }
    end_pass(c, touched);
  }
  free(at);
}

int64_t pbvr_composite_sums(const pbvr_composite* c, int64_t q, float* sum4, float* depth)
{
  const uint64_t* s = c->sum + PBVR_SPLAT_EXACT * (q - c->lo);
  pbvr_splat_to_float(s, sum4, depth);
  return (int64_t)s[3];
}

const uint64_t* pbvr_composite_exact(const pbvr_composite* c, int64_t q)
{
  return c->sum + PBVR_SPLAT_EXACT * (q - c->lo);
}

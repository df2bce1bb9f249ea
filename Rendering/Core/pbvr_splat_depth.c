/* The depth test: a pass drawn into a thread's pass image, whose pixels
 * keep the key (window depth above drawing order) of the nearest particle,
 * the first drawn on a tie, as OpenGL's test LESS against a depth cleared
 * to 1 keeps it, and only where the particle is nearer than the scene's
 * depth and the pixel is open; the pixels a pass touched are listed, so that only they are
 * summed and cleared. With fewer passes than threads, the threads' shares
 * of a pass are merged by their keys. */
#include "pbvr_splat_internal.h"

#include <stdlib.h>

/* Frees a thread's pass image (and zeroes it). */
void pbvr_splat_free_image(pass_image* im)
{
  free(im->key);
  free(im->touched);
  free(im->sum);
  memset(im, 0, sizeof *im);
}

/* A thread's pass image of `pixels`: keys cleared, sums zero; -1 when
 * memory ran out (free it then). */
int pbvr_splat_alloc_image(pass_image* im, size_t pixels)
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

/* Draws the particles first .. last - 1 of block b into the pass image,
 * their ordinals from `ordinal`; returns the number of pixels touched so
 * far. */
int64_t pbvr_splat_draw(const frame* f, const pbvr_splat_block* b, int64_t first, int64_t last,
  uint32_t ordinal, pass_image* im, int64_t touched)
{
  uint64_t* key = im->key;
  const float* scene = f->scene;
  const unsigned char* open = f->open;
  batch bt;
  for (int64_t base = first; base < last; base += BATCH)
  {
    const int m = last - base < BATCH ? (int)(last - base) : BATCH;
    pbvr_splat_project(f, b, base, m, &bt);
    for (int k = 0; k < m; k++)
    {
      if (bt.n[k] < 1)
        continue;
      const float zw = bt.z[k];
      const uint64_t kz = ((uint64_t)pbvr_float_bits(zw) << 32) | (ordinal + (uint32_t)(base - first + k));
      const int x0 = bt.x0[k], y0 = bt.y0[k], x1 = bt.x1[k], y1 = bt.y1[k];
      if (x1 - x0 == 1 && y1 - y0 == 1 && !scene && !open)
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
          const int win = (kz < old) & (!scene || zw < scene[q]) & (!open || open[q]);
          im->touched[touched] = q;
          touched += win & (old == CLEARED);
          key[q] = win ? kz : old;
        }
      }
    }
  }
  return touched;
}

/* Merges the shares of one pass that threads 1 .. T - 1 drew (share[t]
 * touched pixels each) into thread 0's image by their keys, the smallest
 * (the nearest, then the first drawn) winning: the picture of the whole
 * pass, whatever the shares. share[0] becomes the pixels the merged pass
 * touched; the other images are left cleared. */
void pbvr_splat_merge(pass_image* images, int T, int64_t* share)
{
  pass_image* head = &images[0];
  for (int t = 1; t < T; t++)
  {
    pass_image* im = &images[t];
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
}

/* A kept particle's colour, as the vertex shader computes it before the
 * 16-bit packing: the scalar through the lookup table (linear between the
 * entries' middles, clamped to the end entries, log10 with a log table),
 * or its RGB bytes, or white; then, with normals and shading, times the
 * two-sided Lambert headlight clamp(ambient + diffuse |N·L|, 0, 1). Inline
 * in the loop over a pass's kept pixels (pbvr_splat_sums.c). */
#ifndef PBVR_SPLAT_SHADE_H
#define PBVR_SPLAT_SHADE_H

#include "pbvr_splat_internal.h"

#include <math.h>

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

#endif

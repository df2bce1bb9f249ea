/* Projection and rounding: each particle through MCDC in float32 (as the
 * vertex shader computes it), dropped outside the clip volume, its
 * projected side s rounded to floor(s) or floor(s) + 1 by a hash of its
 * position and the seed (the shader's hash, so both paths round alike),
 * and the pixels its square covers by Mesa's rule (pbvr_splat.h). Four
 * particles at a time with GCC's and Clang's vector extensions. */
#include "pbvr_splat_internal.h"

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
  const v4u b[3] = { { pbvr_float_bits(xyz[0]), 0, 0, 0 }, { pbvr_float_bits(xyz[1]), 0, 0, 0 },
    { pbvr_float_bits(xyz[2]), 0, 0, 0 } };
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

/* Projects particles first .. first + m - 1 of block b (the batch:
 * pbvr_splat_internal.h). */
void pbvr_splat_project(const frame* f, const pbvr_splat_block* b, int64_t first, int m,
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

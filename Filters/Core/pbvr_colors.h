/* The particles' output arrays as a renderer and ParaView read them: RGB
 * bytes from a colour table, and the value ranges of 3-vectors (positions,
 * normals, colours) and of the scalars, computed while the arrays are written or in one
 * parallel pass, so that nobody has to scan hundreds of millions of values
 * again to learn them.
 */
#ifndef PBVR_COLORS_H
#define PBVR_COLORS_H

#include <stddef.h>

/* rgb[3 i ..] = the table entry nearest to scalar[i] on [lo, hi] (clamped;
 * `size` RGB entries; lo == hi: entry 0). range[2 c], range[2 c + 1]: the
 * smallest and largest value of component c written; norm: the range of
 * the colours' Euclidean lengths. n == 0: ranges of (0, 0). */
void pbvr_map_colors(const float* scalar, size_t n, const unsigned char* table, int size,
  double lo, double hi, unsigned char* rgb, int threads, double range[6], double norm[2]);

/* The per-component ranges and the range of the lengths of n 3-vectors. */
void pbvr_vec3_ranges(const float* v, size_t n, int threads, double range[6], double norm[2]);

/* The smallest and largest of n values ((0, 0) when n == 0). */
void pbvr_scalar_range(const float* v, size_t n, int threads, double range[2]);

#endif

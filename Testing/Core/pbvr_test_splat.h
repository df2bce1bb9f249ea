/* What the tests of the CPU splat share: a view through the identity
 * (clip = model coordinates, a parallel projection) of a w x h frame, and
 * a seeded uniform generator (splitmix64). */
#ifndef PBVR_TEST_SPLAT_H
#define PBVR_TEST_SPLAT_H

#include "pbvr_splat.h"

#include <stdint.h>
#include <string.h>

static inline void pbvr_test_identity_view(pbvr_splat_view* v, int w, int h, int seed)
{
  memset(v, 0, sizeof *v);
  v->width = w;
  v->height = h;
  for (int k = 0; k < 4; k++)
    v->mcdc[5 * k] = v->mcvc[5 * k] = 1.0;
  for (int k = 0; k < 3; k++)
    v->normal_matrix[4 * k] = 1.0;
  v->parallel = 1;
  v->seed = seed;
  v->max_side = 64;
}

/* qsort's order of doubles. */
static inline int pbvr_test_compare_doubles(const void* a, const void* b)
{
  const double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

/* A uniform number in [0, 1) from *state. */
static inline double pbvr_test_uniform(uint64_t* state)
{
  uint64_t z = (*state += UINT64_C(0x9E3779B97F4A7C15));
  z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
  z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
  return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

#endif

/* Synthetic tetrahedral meshes the project makes itself: n^3 cubes over
 * [-1, 1]^3, each split into 6 tetrahedra around its main diagonal (a
 * conforming split: neighbouring cubes share faces), with an analytic
 * scalar field at the (n+1)^3 points.
 */
#ifndef PBVR_SYNTHETIC_H
#define PBVR_SYNTHETIC_H

#include <stddef.h>
#include <stdint.h>

typedef enum pbvr_field
{
  PBVR_FIELD_MARSCHNER_LOBB = 0, /* Marschner and Lobb 1994, f_M = 6, a = 0.25: values in [0, 1] */
  PBVR_FIELD_DISTANCE = 1        /* distance from the centre: values in [0, sqrt(3)] */
} pbvr_field;

typedef struct pbvr_synthetic
{
  size_t npoints, ncells;
  float* points;   /* 3 per point */
  float* scalars;  /* 1 per point */
  int64_t* tets;   /* 4 per cell */
} pbvr_synthetic;

/* Returns 0, or -1 when out of memory or n < 1. */
int pbvr_synthetic_make(pbvr_synthetic* mesh, int n, pbvr_field field);
/* The cubes of layers k0 <= k < k1 (in z) of the same mesh, with their own
 * (k1 - k0 + 1)(n + 1)^2 points: a piece of it; the pieces of a partition of
 * [0, n) hold every cell once, and the points on their common faces twice. */
int pbvr_synthetic_make_slab(pbvr_synthetic* mesh, int n, int k0, int k1, pbvr_field field);
void pbvr_synthetic_free(pbvr_synthetic* mesh);
double pbvr_synthetic_field(pbvr_field field, double x, double y, double z);

#endif

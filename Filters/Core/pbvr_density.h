/* The density table: opacity transfer function -> particle density ρ(s).
 *
 * Optical model (design note): a ray segment of length u (the scalar opacity
 * unit distance) through constant scalar S has opacity α(S); the extinction
 * is τ = -ln(1 - α) / u, and opaque particles of side l (cross-section l²)
 * reproduce it with the number density ρ = τ / l² particles per unit volume.
 *
 * The table is the paper's piecewise-linear ρ (eq. 1) over the normalised
 * scalar s = (S - range_min) / (range_max - range_min). Its knots are every
 * opacity control point inside the range plus the knots of `resolution`
 * uniform intervals, so a peak narrower than the uniform spacing is never
 * missed; the uniform knots follow the curvature of -ln(1 - α) between
 * control points. A uniform knot where α is constant between its control
 * points is left out: ρ is constant there and the knot would change nothing
 * but the cost of every cell whose values span it.
 *
 * α is capped at PBVR_ALPHA_CAP = 1 - 2^-20: an opacity of 1 would need an
 * infinite density. At the cap a segment of length u transmits 2^-20 (about
 * 1e-6) of the light, and ρ l² u = 20 ln 2 ≈ 13.9 particles cover each
 * pixel-sized column per unit distance.
 *
 * Outside [0, 1] the table is constant at its end values, as ParaView's
 * opacity functions clamp. A transfer function that is zero everywhere gives
 * an empty table (n == 0, M == 0) whose ρ is zero: no particles, no division.
 */
#ifndef PBVR_DENSITY_H
#define PBVR_DENSITY_H

#include <stddef.h>

#define PBVR_ALPHA_CAP (1.0 - 0x1.0p-20)

typedef struct pbvr_density_table
{
  int n;         /* number of knots; 0 for an all-zero TF */
  double* s;     /* knot positions, normalised, non-decreasing, s[0] = 0, s[n-1] = 1 */
  double* rho;   /* ρ at the knots, particles per unit volume */
  double* cum;   /* cum[k] = ∫_0^{s[k]} ρ ds */
  double M;      /* ∫_0^1 ρ(s) ds: the paper's M */
  double rho_max;
  double range_min, range_max; /* the TF's scalar range, data units */
  double unit_distance;        /* u */
  double particle_side;        /* l */
  /* For pbvr_density_interval in O(1): bucket[j] is the interval that holds
   * j / nbuckets (NULL: a binary search). */
  int* bucket;
  int nbuckets;
} pbvr_density_table;

/* Opacity control points (x[i] in data units, increasing; alpha[i] in [0, 1]),
 * piecewise linear between them and clamped beyond, as vtkPiecewiseFunction.
 * Returns 0, or a negative pbvr error code (bad range, u or l <= 0, NaN, x
 * not sorted, no points, or u and l so small that ρ overflows). */
int pbvr_density_build(pbvr_density_table* table, const double* x, const double* alpha,
  int npoints, double range_min, double range_max, double unit_distance,
  double particle_side, int resolution);

void pbvr_density_free(pbvr_density_table* table);

/* The opacity of the control points at data value S (clamped at the ends). */
double pbvr_opacity_eval(const double* x, const double* alpha, int npoints, double S);

/* Index k of the knot interval [s[k], s[k+1]) that holds s, clamped to
 * [0, n-2]. Needs n >= 2. */
int pbvr_density_interval(const pbvr_density_table* table, double s);

/* The k with knots[k] <= x < knots[k + 1], by bisection, given knots
 * ascending and knots[lo] <= x < knots[hi] (the table's knots, a box's). */
static inline int pbvr_knot_search(const double* knots, int lo, int hi, double x)
{
  while (hi - lo > 1)
  {
    int mid = (lo + hi) / 2;
    if (knots[mid] <= x)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

/* ρ(s), constant beyond [0, 1]. */
double pbvr_density_eval(const pbvr_density_table* table, double s);

/* ∫_0^s ρ (negative below 0; ρ constant beyond [0, 1]). */
double pbvr_density_integral(const pbvr_density_table* table, double s);
/* max ρ over [a, b]. */
double pbvr_density_max(const pbvr_density_table* table, double a, double b);

/* The support: ρ(s) > 0 only for s in the open interval (*lo, *hi), which
 * may reach -INFINITY or INFINITY (ρ is constant beyond [0, 1]). Returns 0
 * for a table that is zero everywhere (or empty), 1 otherwise. */
int pbvr_density_support(const pbvr_density_table* table, double* lo, double* hi);

#endif

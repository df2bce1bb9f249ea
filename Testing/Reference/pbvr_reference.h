/* An independent reference for the integrals of the core, in long double:
 * used by the core's tests and by pbvr-bench's "exact" column.
 *
 * ∫_tet ρ(s(x)) dx = ∫ ρ(s) A(s) / |∇s| ds (coarea formula), with A(s) the
 * GEOMETRIC area of the cross-section polygon {x in tet : s(x) = s}: the
 * plane is intersected with the six edges, the 3 or 4 points are ordered by
 * angle around their centroid and the fan of triangles is summed. No
 * B-spline formula is used. ρ is the table's own knots interpolated here
 * linearly, clamped outside [s_0, s_{n-1}].
 *
 * The s interval is split at the four vertex values and every table knot;
 * on each sub-interval ρ is linear and A quadratic, so ρ A is a cubic and
 * an 8-point Gauss-Legendre rule (nodes computed in long double) is exact
 * up to rounding.
 */
#ifndef PBVR_REFERENCE_H
#define PBVR_REFERENCE_H

#include "pbvr_density.h"
#include "pbvr_sampler.h"

typedef struct pbvr_ref_tet
{
  long double v[4][3]; /* object space */
  long double t[4];    /* normalised scalars */
  long double g[3];    /* gradient of the normalised scalar */
  long double gnorm, volume, det;
  long double tmin, tmax;
} pbvr_ref_tet;

typedef struct pbvr_ref_cdf
{
  const pbvr_density_table* table;
  const pbvr_ref_tet* tet;
  int nb;
  long double* bp;  /* breakpoints */
  long double* cum; /* ∫ ρ A up to bp[k] */
  long double total;
} pbvr_ref_cdf;

/* ρ(s) from the table's knot arrays: linear between knots, constant beyond
 * the ends. At a doubled knot (a step) the right value. */
long double pbvr_ref_rho(const pbvr_density_table* t, long double s);

void pbvr_ref_tet_init(pbvr_ref_tet* r, const double v[4][3], const double S[4], double range_min,
  double range_max);

/* An orthonormal basis (ea, eb) of the planes s = const. */
void pbvr_ref_plane_basis(const pbvr_ref_tet* r, long double ea[3], long double eb[3]);

/* The cross-section polygon at level s, its points ordered by angle around
 * their centroid (in the basis ea, eb); returns the number of points. The
 * plane is intersected with the edges whose end values strictly bracket s. */
int pbvr_ref_section(const pbvr_ref_tet* r, long double s, long double pts[4][3]);

/* Area of the cross-section at level s: the fan of triangles around the
 * centroid of the ordered polygon. */
long double pbvr_ref_area(const pbvr_ref_tet* r, long double s);

/* The expected count ∫_tet ρ(s(x)) dx. A cell with four equal values is
 * V ρ(t0). */
long double pbvr_ref_count(const pbvr_density_table* t, const pbvr_ref_tet* r);

void pbvr_ref_cdf_init(pbvr_ref_cdf* c, const pbvr_density_table* t, const pbvr_ref_tet* r);

void pbvr_ref_cdf_free(pbvr_ref_cdf* c);

long double pbvr_ref_cdf_eval(const pbvr_ref_cdf* c, long double s);

/* R times the sum over a mesh's cells of pbvr_ref_count: the reference for
 * a whole mesh. Cells that the core classes invalid or zero-volume
 * (pbvr_tet.h) count 0, as they get no particles. OpenMP over cells. */
long double pbvr_ref_mesh_count(const pbvr_density_table* t, const pbvr_mesh* mesh, int R);

#endif

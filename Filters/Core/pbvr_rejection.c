#include "pbvr_rejection.h"

int pbvr_rejection_draw(const pbvr_density_table* table, const pbvr_tet* tet, double rho_max,
  pbvr_rng* rng, double x[3], double* s)
{
  if (!(rho_max > 0.0))
    return 0;
  for (int trial = 0; trial < PBVR_REJECTION_MAX_TRIALS; ++trial)
  {
    pbvr_tet_uniform_point(tet, rng, x);
    double v = pbvr_tet_scalar(tet, x);
    if (pbvr_rng_uniform(rng) * rho_max < pbvr_density_eval(table, v))
    {
      *s = v;
      return 1;
    }
  }
  return 0;
}

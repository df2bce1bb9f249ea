#include "pbvr_montecarlo.h"

double pbvr_montecarlo_count(
  const pbvr_density_table* table, const pbvr_tet* tet, int K, pbvr_rng* rng)
{
  if (tet->status == PBVR_TET_INVALID || tet->status == PBVR_TET_ZERO_VOLUME || K <= 0)
    return 0.0;
  double sum = 0.0;
  for (int k = 0; k < K; ++k)
  {
    double x[3];
    pbvr_tet_uniform_point(tet, rng, x);
    sum += pbvr_density_eval(table, pbvr_tet_scalar(tet, x));
  }
  return tet->volume * sum / K;
}

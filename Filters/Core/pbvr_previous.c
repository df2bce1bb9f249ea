#include "pbvr_previous.h"

double pbvr_previous_count(const pbvr_density_table* table, const pbvr_tet* tet)
{
  if (tet->status == PBVR_TET_INVALID || tet->status == PBVR_TET_ZERO_VOLUME)
    return 0.0;
  double mean = 0.25 * (tet->t[0] + tet->t[1] + tet->t[2] + tet->t[3]);
  return tet->volume * pbvr_density_eval(table, mean);
}

static double interpolated(const pbvr_metropolis* chain, const pbvr_tet* tet, const double x[3])
{
  double b[3];
  pbvr_tet_barycentric(tet, x, b);
  return (1.0 - b[0] - b[1] - b[2]) * chain->rho_vertex[0] + b[0] * chain->rho_vertex[1] +
    b[1] * chain->rho_vertex[2] + b[2] * chain->rho_vertex[3];
}

void pbvr_metropolis_start(
  pbvr_metropolis* chain, const pbvr_density_table* table, const pbvr_tet* tet, pbvr_rng* rng)
{
  for (int i = 0; i < 4; ++i)
    chain->rho_vertex[i] = pbvr_density_eval(table, tet->t[i]);
  pbvr_tet_uniform_point(tet, rng, chain->x);
  chain->rho = interpolated(chain, tet, chain->x);
}

void pbvr_metropolis_step(pbvr_metropolis* chain, const pbvr_tet* tet, pbvr_rng* rng)
{
  double y[3];
  pbvr_tet_uniform_point(tet, rng, y);
  double rho_y = interpolated(chain, tet, y);
  if (chain->rho <= 0.0 || pbvr_rng_uniform(rng) * chain->rho < rho_y)
  {
    chain->x[0] = y[0];
    chain->x[1] = y[1];
    chain->x[2] = y[2];
    chain->rho = rho_y;
  }
}

/* Monte Carlo integration of the particle count, the accuracy baseline of
 * the paper's figure 2: n = V mean ρ(s(x_k)) over K uniform points x_k in
 * the cell. Its error falls as K^-1/2 with a constant set by the spread of
 * ρ over the cell, which a narrow opacity peak makes large.
 */
#ifndef PBVR_MONTECARLO_H
#define PBVR_MONTECARLO_H

#include "pbvr_density.h"
#include "pbvr_rng.h"
#include "pbvr_tet.h"

double pbvr_montecarlo_count(
  const pbvr_density_table* table, const pbvr_tet* tet, int K, pbvr_rng* rng);

#endif

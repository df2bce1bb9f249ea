/* Rejection sampling of a particle in a tet (von Neumann): uniform points,
 * each kept with probability ρ(s) / ρ_max, ρ_max the maximum of ρ over the
 * cell's scalar range. Layered sampling fills its shortage and its thin
 * cells this way, Monte Carlo places its particles this way.
 *
 * The acceptance rate is the ratio of the mean to the maximum of ρ in the
 * cell, which a narrow opacity peak inside a wide cell drives towards 0. The
 * loop is therefore bounded: after PBVR_REJECTION_MAX_TRIALS rejections it
 * reports failure, and the caller draws that particle exactly instead (the
 * same target density, so the result stays unbiased), counting the event.
 */
#ifndef PBVR_REJECTION_H
#define PBVR_REJECTION_H

#include "pbvr_density.h"
#include "pbvr_rng.h"
#include "pbvr_tet.h"

#define PBVR_REJECTION_MAX_TRIALS 1000

/* Returns 1 with a local position and normalised scalar, 0 on failure. */
int pbvr_rejection_draw(const pbvr_density_table* table, const pbvr_tet* tet, double rho_max,
  pbvr_rng* rng, double x[3], double* s);

#endif

/* The previous technique (the paper's T2) and Metropolis placement.
 *
 * Count: single-point integration, n = V ρ(mean of the four vertex values).
 * It is exact where ρ is linear over the cell and misses any opacity peak
 * that lies between the cell's mean and its vertex values: the perforated
 * isosurfaces of the paper's figures 4 and 5.
 *
 * PREVIOUS places its particles uniformly in the cell. METROPOLIS (Kawamura,
 * Sakamoto and Koyamada 2010) places them with a Metropolis chain whose
 * target is ρ interpolated linearly from its values at the four vertices:
 * independent uniform proposals y, accepted with min(1, ρ(y) / ρ(x)); every
 * step emits the chain's current point, so a rejection repeats a position.
 * The chain starts at a uniform point. The work is one proposal per
 * particle, with no unbounded loop (KVS stops after 10 n rejections and
 * leaves the remaining slots unwritten).
 */
#ifndef PBVR_PREVIOUS_H
#define PBVR_PREVIOUS_H

#include "pbvr_density.h"
#include "pbvr_rng.h"
#include "pbvr_tet.h"

double pbvr_previous_count(const pbvr_density_table* table, const pbvr_tet* tet);

/* A Metropolis chain in one cell. */
typedef struct pbvr_metropolis
{
  double rho_vertex[4]; /* ρ at the vertices, in vertex order */
  double x[3];          /* current point, local frame */
  double rho;           /* interpolated ρ at x */
} pbvr_metropolis;

void pbvr_metropolis_start(
  pbvr_metropolis* chain, const pbvr_density_table* table, const pbvr_tet* tet, pbvr_rng* rng);

/* One step; the chain's point after it is the particle. */
void pbvr_metropolis_step(pbvr_metropolis* chain, const pbvr_tet* tet, pbvr_rng* rng);

#endif

/* The hierarchy over the cells of a mesh's index (pbvr_mesh.h): cells,
 * chunks of PBVR_CHUNK cells, nodes of PBVR_NODE_CHUNKS chunks. What it is
 * for: the particle budget's expected count in time proportional to the
 * nodes, not the cells, and the same for any partition of the mesh.
 *
 * Each node keeps the range of its chunks' values, the box of their
 * points, and its cells' volume per bin of value: PBVR_NODE_BINS equal bins
 * over [bins_lo, bins_hi], a range the caller gives (the scene's, the same
 * on every process), each cell's volume spread evenly over its [min, max]
 * (all in one bin for a flat cell; none for a cell with a NaN value).
 *
 * The estimate. Cell c's binned expected count per pass is
 *   Ê_c = V_c Σ_k w_ck ρ̄_k 2^j_c,
 * w_ck the fraction of [min_c, max_c] in bin k, ρ̄_k the mean of ρ over bin
 * k (exact, from the table's integral), j_c the cell's level of camera
 * sizing (0 without), for every cell not outside the view. It is the exact
 * n of a cell whose values were spread evenly over its range and whose ρ
 * were constant on each bin; how far the sum is from the exact one is
 * measured in docs/hierarchy.md. A node wholly inside the view planes
 * whose box has one level adds Σ_k bins_k ρ̄_k 2^j, which is the sum of its
 * cells' Ê_c; any other node is summed chunk by chunk (a chunk outside the
 * view adds nothing) and cell by cell, each cell's Ê_c from its range, its
 * volume and, for the view and the level, its points. Each cell's Ê_c is
 * its own, so the total is the same for any partition of the mesh, to the
 * rounding of the sums (about 1e-15 of it).
 */
#ifndef PBVR_HIERARCHY_H
#define PBVR_HIERARCHY_H

#include "pbvr_sampler.h"

/* The nodes' ranges and boxes from the index's chunks (the bins are left
 * unbinned). Returns PBVR_OK or PBVR_ERR_MEMORY (then no nodes). */
int pbvr_hierarchy_build(pbvr_mesh_index* index);
/* The nodes' ranges again from the chunks' (after new values); unbins. */
void pbvr_hierarchy_update_ranges(pbvr_mesh_index* index);
/* Bins the nodes' volumes over [lo, hi] (lo < hi, data units) unless they
 * are binned over it already. Returns PBVR_OK, PBVR_ERR_ARGUMENT or
 * PBVR_ERR_MEMORY. */
int pbvr_hierarchy_bin(pbvr_mesh_index* index, double lo, double hi, int threads);
void pbvr_hierarchy_free(pbvr_mesh_index* index);

/* Σ R Ê_c over the mesh (above), R = params.repeat_level, with its view
 * planes and sizing; the mesh's index binned. Returns PBVR_OK, or
 * PBVR_ERR_ARGUMENT (no index, not binned), or PBVR_ERR_MESH. */
int pbvr_hierarchy_estimate(const pbvr_mesh* mesh, const pbvr_density_table* table,
  const pbvr_params* params, double* estimate);

#endif

/* A block's particles as the counting pass makes them (an internal header
 * of the core): each cell is counted and, where it makes particles, filled
 * in the same visit (its tet set up once, its exact pieces built once), its
 * particles appended in cell order with their bucket; after the scan each
 * block's particles are scattered into their slices of the output, in the
 * order a separate filling pass would write them (bucket by bucket, block
 * by block, cell by cell), so the output is the same, byte for byte.
 * A cell of more than PBVR_STAGE_MAX_PER_CELL particles is deferred: filled
 * at the scatter straight into the output, in its place.
 * Memory: the staged particles and the output are both held during the
 * scatter, block by block freed as it goes.
 */
#ifndef PBVR_STAGING_H
#define PBVR_STAGING_H

#include "pbvr_sampler.h"

#include <stddef.h>
#include <stdint.h>

/* A cell of many particles is not staged: it is filled straight into the
 * output at the scatter, where its place in the block's cell order comes
 * (its set-up done again costs little beside its particles, and staging
 * them would cost a copy each). */
#define PBVR_STAGE_MAX_PER_CELL 32
typedef struct deferred_cell
{
  size_t at; /* the staged particles before it */
  size_t c, count, N_in;
  double n;
} deferred_cell;

typedef struct block_stage
{
  pbvr_particles p; /* count, xyz, scalar, normal (with normals), pass; no offsets */
  uint32_t* bucket; /* per particle: its output bucket */
  size_t cap;
  size_t hint;      /* the first room to make (the thread's last block's count): fewer copies */
  deferred_cell* deferred; /* in cell order */
  size_t ndeferred, deferred_cap;
} block_stage;

/* Cell c, of `count` particles, to be filled at the scatter after the
 * particles staged so far; PBVR_OK or PBVR_ERR_MEMORY. */
int pbvr_stage_defer(block_stage* stage, size_t c, size_t count, double n, size_t N_in);

/* Room for `more` particles after the stage's count; PBVR_OK or PBVR_ERR_MEMORY. */
int pbvr_stage_grow(block_stage* stage, size_t more, int normals);
static inline int pbvr_stage_reserve(block_stage* stage, size_t more, int normals)
{
  return stage->p.count + more <= stage->cap ? 0 : pbvr_stage_grow(stage, more, normals);
}
/* The stage's arrays cut to its particles once its block is counted: the
 * room grown ahead is not held through the scatter. */
void pbvr_stage_fit(block_stage* stage, int normals);
void pbvr_stage_free(block_stage* stage);
/* The stage's particles [from, to) into out at next[bucket]++ (next: the
 * block's starts per bucket, from the scan). */
void pbvr_stage_scatter(const block_stage* stage, size_t from, size_t to, pbvr_particles* out,
  size_t* next);

#endif

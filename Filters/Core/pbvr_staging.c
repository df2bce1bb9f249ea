/* A block's staged particles (pbvr_staging.h). */
#include "pbvr_staging.h"

#include "pbvr_cells.h"
#include "pbvr_error.h"

#include <stdlib.h>
#include <string.h>

void pbvr_stage_free(block_stage* st)
{
  pbvr_particles_free(&st->p);
  free(st->bucket);
  free(st->deferred);
  memset(st, 0, sizeof(*st));
}

/* *array grown to cap elements of size bytes; 0 when out of memory. */
static int grow(void** array, size_t cap, size_t size)
{
  void* g = realloc(*array, cap * size);
  if (!g)
    return 0;
  *array = g;
  return 1;
}

int pbvr_stage_grow(block_stage* st, size_t more, int normals)
{
  const size_t need = st->p.count + more;
  size_t cap = st->cap ? 2 * st->cap : (st->hint > 1024 ? st->hint : 1024);
  cap = cap < need ? need : cap;
  if (!grow((void**)&st->p.xyz, cap, 3 * sizeof(float)) ||
    !grow((void**)&st->p.scalar, cap, sizeof(float)) ||
    !grow((void**)&st->p.pass, cap, sizeof(uint16_t)) ||
    !grow((void**)&st->bucket, cap, sizeof(uint32_t)) ||
    (normals && !grow((void**)&st->p.normal, cap, 3 * sizeof(float))))
    return PBVR_ERR_MEMORY;
  st->cap = cap;
  return PBVR_OK;
}

void pbvr_stage_fit(block_stage* st, int normals)
{
  const size_t n = st->p.count;
  if (st->cap == n)
    return;
  if (n == 0)
  {
    pbvr_particles_free(&st->p);
    free(st->bucket);
    st->bucket = NULL;
    st->cap = 0;
    return;
  }
  /* Shrinking keeps the data and frees the tail (it cannot fail in a way
   * that loses them: a failed realloc leaves the larger array). */
  grow((void**)&st->p.xyz, n, 3 * sizeof(float));
  grow((void**)&st->p.scalar, n, sizeof(float));
  grow((void**)&st->p.pass, n, sizeof(uint16_t));
  grow((void**)&st->bucket, n, sizeof(uint32_t));
  if (normals)
    grow((void**)&st->p.normal, n, 3 * sizeof(float));
  st->cap = n;
}

int pbvr_stage_defer(block_stage* st, size_t c, size_t count, double n, size_t N_in)
{
  if (st->ndeferred == st->deferred_cap)
  {
    const size_t cap = st->deferred_cap ? 2 * st->deferred_cap : 16;
    if (!grow((void**)&st->deferred, cap, sizeof(deferred_cell)))
      return PBVR_ERR_MEMORY;
    st->deferred_cap = cap;
  }
  st->deferred[st->ndeferred++] = (deferred_cell){ st->p.count, c, count, N_in, n };
  return PBVR_OK;
}

void pbvr_stage_scatter(const block_stage* st, size_t from, size_t to, pbvr_particles* out,
  size_t* next)
{
  if (from >= to)
    return;
  const pbvr_particles* p = &st->p;
  for (size_t i = from; i < to; ++i)
  {
    const size_t j = next[st->bucket[i]]++;
    memcpy(out->xyz + 3 * j, p->xyz + 3 * i, 3 * sizeof(float));
    out->scalar[j] = p->scalar[i];
    out->pass[j] = p->pass[i];
    if (out->normal)
      memcpy(out->normal + 3 * j, p->normal + 3 * i, 3 * sizeof(float));
  }
}

int pbvr_stage_place(const run_context* ctx, block_stage* st, pbvr_particles* out, size_t* next,
  scratch* s, cell_tallies* tally)
{
  writer w = pbvr_writer_make(ctx, NULL, out, next);
  size_t from = 0;
  int err = PBVR_OK;
  for (size_t d = 0; d < st->ndeferred && err == PBVR_OK; ++d)
  {
    const deferred_cell* dc = &st->deferred[d];
    pbvr_stage_scatter(st, from, dc->at, out, next);
    from = dc->at;
    pbvr_tet tet;
    uint64_t key;
    pbvr_cell_load(ctx, dc->c, &tet, &key); /* ids were checked by the counting pass */
    w.base = (size_t)pbvr_cell_level(ctx, &tet) * (size_t)ctx->params->repeat_level;
    w.ids = ctx->mesh->tets + 4 * dc->c;
    s->npieces = 0;
    err = pbvr_cell_fill(ctx, &tet, key, dc->count, dc->n, dc->N_in, &w, s, tally);
  }
  pbvr_stage_scatter(st, from, st->p.count, out, next);
  pbvr_stage_free(st);
  return err;
}

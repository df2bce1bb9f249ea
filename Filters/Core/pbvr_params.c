/* A run's parameters (pbvr_sampler.h): their defaults, and the checks a
 * run makes of them (and of its mesh and table) before it starts. */
#include "pbvr_cells.h"
#include "pbvr_error.h"
#include "pbvr_view.h"

#include <math.h>
#include <string.h>

void pbvr_params_default(pbvr_params* p)
{
  memset(p, 0, sizeof(*p));
  p->method = PBVR_EXACT;
  p->repeat_level = 1;
  p->seed = 1;
  p->delta = 1.0 / 1024.0;
  p->samples = 64;
}

int pbvr_params_check(const pbvr_mesh* mesh, const pbvr_density_table* table, const pbvr_params* p)
{
  if (!mesh || !table || !p || p->repeat_level < 1 || p->repeat_level > 65535 ||
    p->first_pass < 0 || p->first_pass + p->repeat_level > 65536 ||
    !(p->delta >= 0.0) || (int)p->method < 0 || (int)p->method >= PBVR_METHOD_COUNT ||
    (p->method == PBVR_MONTECARLO && p->samples < 1) || p->threads < 0 ||
    (p->order != PBVR_ORDER_PASS && p->order != PBVR_ORDER_CELL) || p->view_plane_count < 0 ||
    (p->view_plane_count > 0 && !p->view_planes) ||
    (p->region && (p->region->width < 1 || p->region->height < 1 || p->region->tile < 1 ||
                    !p->region->open_tiles)))
    return PBVR_ERR_ARGUMENT;
  if (p->first_pass > 0 && pbvr_cell_method(p->method)->shared)
    return PBVR_ERR_ARGUMENT;
  if ((p->cell_n_known && !p->cell_n) ||
    (p->cell_n && (pbvr_cell_method(p->method)->shared || p->sizing ||
                    (pbvr_cell_method(p->method)->pregen && !p->cell_n_in))))
    return PBVR_ERR_ARGUMENT;
  const pbvr_sizing* z = p->sizing;
  if (z && (z->level_max < z->level_min || z->level_max - z->level_min >= 64 ||
             !(z->pixel > 0.0) || !(z->per_depth >= 0.0) || !isfinite(z->pixel) ||
             !isfinite(z->per_depth) || !(table->particle_side > 0.0)))
    return PBVR_ERR_ARGUMENT;
  if (mesh->ncells > 0 && (!mesh->tets || !mesh->points || !mesh->scalars))
    return PBVR_ERR_ARGUMENT;
  if (table->n > 0 && !(table->range_max > table->range_min))
    return PBVR_ERR_ARGUMENT;
  if (pbvr_cell_method(p->method)->pregen &&
    (!p->pregen || (table->n > 0 && table->M > 0.0 && p->pregen->N == 0)))
    return PBVR_ERR_NO_PREGEN;
  const pbvr_mesh_index* ix = mesh->index;
  if (ix && (ix->ncells != mesh->ncells || ix->npoints != mesh->npoints))
    return PBVR_ERR_ARGUMENT;
  return PBVR_OK;
}

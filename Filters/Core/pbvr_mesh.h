/* The tetrahedral mesh as the sampler reads it, the cell keys, and the
 * mesh's index: what the sampler can keep between runs on the same mesh.
 *
 * Cell keys: a global cell id where the caller has one, otherwise a hash of
 * the cell's four points (pbvr_cell_key_from_points) that does not depend
 * on their order in the cell, nor on the partition of the mesh.
 *
 * The index (optional) holds what depends on the mesh and its data values
 * but not on the transfer function, so a run after a TF edit reads less:
 *  - each point's hash, from which a cell's key is hashed when it is needed
 *    (pbvr_mesh_index_cell_key: four reads, no coordinates);
 *  - each cell's range of data values [min, max] as floats rounded outward;
 *  - each cell's volume V rounded up to 16 bits (the bound thinning draws
 *    against, pbvr_sampler.h; the estimates take the middle of its step);
 *  - the range of each chunk of PBVR_CHUNK consecutive cells, and the
 *    bounding box of its cells' points (for the view planes, pbvr_sampler.h);
 *  - the nodes over the chunks, PBVR_NODE_CHUNKS chunks each, with their
 *    range, box and volume per bin of value (pbvr_hierarchy.h).
 * With an index, a chunk or a cell whose range lies surely outside the TF's
 * support is skipped without reading its points; "surely" allows for the
 * rounding of the floats and of the normalisation, and a cell near the edge
 * goes through the exact test of its four values, so the particles and the
 * statistics are those of a run without the index, bit for bit.
 * Memory: 8 bytes per point and 10 per cell (plus 56 per chunk and
 * 56 + 8 PBVR_NODE_BINS per node: 0.26 bytes per cell).
 *
 * A second point array (optional, `carried`): the value each particle
 * carries. The density follows `scalars`, through the density table; each
 * particle then carries `carried` interpolated linearly at its position in
 * its tet (its barycentric coordinates), the value a renderer colours by
 * (colour by one variable, opacity by another). NULL: each particle carries
 * its sampled value, as without it, bit for bit.
 */
#ifndef PBVR_MESH_H
#define PBVR_MESH_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#define PBVR_CHUNK 64
#define PBVR_NODE_CHUNKS 64 /* chunks per node of the hierarchy: 4096 cells */
#define PBVR_NODE_BINS 128  /* bins of value per node */

typedef enum pbvr_type
{
  PBVR_FLOAT32 = 0,
  PBVR_FLOAT64 = 1
} pbvr_type;

typedef struct pbvr_mesh_index
{
  size_t npoints, ncells;
  uint64_t* point_keys; /* 1 per point */
  float* cell_range;    /* 2 per cell: min, max (NaN in a value: -inf, inf) */
  uint16_t* cell_volume; /* 1 per cell: V rounded up to 16 bits (pbvr_volume_above) */
  float* chunk_range;   /* 2 per chunk of PBVR_CHUNK cells */
  double* chunk_box;    /* 6 per chunk: min x, y, z, then max x, y, z of its cells' points */
  /* The hierarchy (pbvr_hierarchy.h): nodes of PBVR_NODE_CHUNKS chunks. */
  size_t nnodes;
  float* node_range;    /* 2 per node */
  double* node_box;     /* 6 per node */
  double bins_lo, bins_hi; /* the bins' range, data units (lo > hi: not binned yet) */
  double* node_bins;    /* PBVR_NODE_BINS per node: its cells' volume in each bin of value */
} pbvr_mesh_index;

typedef struct pbvr_mesh
{
  size_t npoints, ncells;
  const void* points;       /* 3 per point */
  pbvr_type points_type;
  const void* scalars;      /* 1 per point, data units */
  pbvr_type scalars_type;
  const int64_t* tets;      /* 4 point ids per cell */
  const uint64_t* cell_keys; /* NULL: keys from the points */
  const pbvr_mesh_index* index; /* NULL: none; else built for this mesh by pbvr_mesh_index_build */
  const void* carried;      /* NULL, or 1 per point, data units: what each particle carries */
  pbvr_type carried_type;
} pbvr_mesh;

/* A cell's volume in 16 bits: the high half of V's float after its sign
 * bit (0), 8 bits of exponent and 8 of mantissa, rounded up, so V lies in
 * (the code below's value, the code's]: at most 0.4 % below it. A NaN or
 * infinite V is INFINITY (0xFF00). */
#define PBVR_VOLUME_INFINITE 0xFF00u
uint16_t pbvr_volume_code(double V);
static inline double pbvr_volume_of_bits(uint32_t bits)
{
  float f;
  memcpy(&f, &bits, sizeof(f));
  return (double)f;
}
/* The code's value: at least V (for bounds). */
static inline double pbvr_volume_above(uint16_t code)
{
  return code >= PBVR_VOLUME_INFINITE ? INFINITY : pbvr_volume_of_bits((uint32_t)code << 15);
}
/* The middle of the code's step: V within 0.2 % (for estimates). */
static inline double pbvr_volume_middle(uint16_t code)
{
  if (code == 0 || code >= PBVR_VOLUME_INFINITE)
    return pbvr_volume_above(code);
  return 0.5 * (pbvr_volume_of_bits((uint32_t)code << 15) +
    pbvr_volume_of_bits((uint32_t)(code - 1) << 15));
}

/* Element i of an array of the given type, as a double. */
static inline double pbvr_read_value(const void* data, pbvr_type type, size_t i)
{
  return type == PBVR_FLOAT64 ? ((const double*)data)[i] : (double)((const float*)data)[i];
}

/* Hash of one point's coordinates (-0 and +0 alike). */
uint64_t pbvr_point_key(const double x[3]);
/* The key of a cell from its points' hashes, in any order. */
uint64_t pbvr_cell_key(const uint64_t point_keys[4]);
uint64_t pbvr_cell_key_from_points(const double v[4][3]);
/* The key of cell c of `mesh` from the point hashes of its index (0 for a
 * point id out of range, which the index's build has ruled out). */
uint64_t pbvr_mesh_index_cell_key(const pbvr_mesh_index* index, const pbvr_mesh* mesh, size_t c);

/* The four vertices and data values of cell c, as the sampler reads them;
 * returns 0 when a point id is out of range. */
int pbvr_mesh_cell(const pbvr_mesh* mesh, size_t c, double v[4][3], double S[4]);

/* Builds the index of `mesh` (ignores mesh->index) with `threads` OpenMP
 * threads (0: the default). Returns PBVR_OK, PBVR_ERR_MEMORY, or
 * PBVR_ERR_MESH for a point id out of range (then the index is empty). */
int pbvr_mesh_index_build(pbvr_mesh_index* index, const pbvr_mesh* mesh, int threads);
/* Recomputes the cell and chunk ranges of `index`, built for a mesh with
 * the same points and tets as `mesh`, from mesh's scalars now (a new time
 * step on the same cells); the point keys and chunk boxes, which depend on
 * the points alone, are kept. The ranges are those pbvr_mesh_index_build
 * gives, bit for bit. Returns PBVR_OK, PBVR_ERR_ARGUMENT when the index is
 * empty or its counts are not the mesh's (then it is left as it was), or
 * PBVR_ERR_MESH for a point id out of range (then the index is empty). */
int pbvr_mesh_index_update_ranges(pbvr_mesh_index* index, const pbvr_mesh* mesh, int threads);
void pbvr_mesh_index_free(pbvr_mesh_index* index);

#endif

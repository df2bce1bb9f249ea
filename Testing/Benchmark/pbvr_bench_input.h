/* A tetrahedral mesh read from a file for the benchmark (C interface to
 * VTK's readers, compiled only where ParaView's VTK is present). */
#ifndef PBVR_BENCH_INPUT_H
#define PBVR_BENCH_INPUT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pbvr_bench_mesh
{
  size_t npoints, ncells;
  double* points;  /* 3 per point */
  double* scalars; /* 1 per point */
  int64_t* tets;   /* 4 per cell */
  size_t skipped;  /* cells that are not linear tetrahedra */
} pbvr_bench_mesh;

/* Reads a .vtu (or legacy .vtk) unstructured grid and its point array
 * `array` (NULL or "": the active scalars, else the first point array; a
 * vector array by magnitude). Returns 0, or -1 with a message in err. */
int pbvr_bench_read(const char* path, const char* array, pbvr_bench_mesh* mesh, char* err, int errlen);

void pbvr_bench_mesh_free(pbvr_bench_mesh* mesh);

#ifdef __cplusplus
}
#endif

#endif

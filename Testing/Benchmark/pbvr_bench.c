/* pbvr-bench: sampling time and count accuracy of every method, as CSV.
 *
 * One header line, then one row per (method, N or K, threads, trial). The
 * particle size is l = D / P (D the diagonal of the mesh's bounds, P the
 * image resolution), the unit distance u defaults to ParaView's default for
 * volume rendering, D / cbrt(cells). "exact" is the expected count for the
 * same table and R from an independent quadrature (Testing/Reference, not
 * EXACT's formula); rel_error = |estimate - exact| / exact.
 */
#include "pbvr_error.h"
#include "pbvr_hierarchy.h"
#include "pbvr_layered.h"
#include "pbvr_reference.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_tf_json.h"
#ifdef PBVR_BENCH_HAVE_VTK
#include "pbvr_bench_input.h"
#endif

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LIST 32

static void usage(FILE* f)
{
  fprintf(f,
    "usage: pbvr-bench (--input FILE.vtu [--array NAME] | --synthetic CUBES_PER_AXIS | --tet)\n"
    "                  --method exact|layered|layered-paper|previous|metropolis|montecarlo[,...]\n"
    "                  [--pregen N[,N...]] [--samples K[,K...]] [--delta D] [--threads T[,T...]]\n"
    "                  [--seed S] [--trials T] [--repeat R] [--resolution P] [--unit-distance U]\n"
    "                  [--tf FILE.json] [--peak-width W] [--field marschner-lobb|distance]\n"
    "                  [--table-resolution T] [--count-only] [--no-index] [--thinning] [--no-header]\n"
    "                  [--dataset NAME]\n"
    "\n"
    "  --input FILE       a .vtu (or legacy .vtk) unstructured grid; its linear tets are sampled\n"
    "  --array NAME       the point array to sample (default: the active scalars; vectors by magnitude)\n"
    "  --synthetic N      N^3 cubes over [-1,1]^3, 6 tets each (6 N^3 cells), analytic field\n"
    "  --field F          the synthetic field: marschner-lobb (default) or distance\n"
    "  --tet              one fixed tetrahedron with values 0, 0.35, 0.8, 1 (the paper's figure 2)\n"
    "  --tet-points X0,Y0,Z0,...,Z3  the single tetrahedron's 4 vertices instead (implies --tet)\n"
    "  --tet-values S0,S1,S2,S3      its 4 values instead (implies --tet)\n"
    "  --method M,...     samplers to run, one row each (layered: independent passes and a box\n"
    "                     covering the data; layered-paper: the paper's layered sampling)\n"
    "  --pregen N,...     LAYERED: pre-generated particles (default 100000)\n"
    "  --samples K,...    MONTECARLO: points per cell (default 64)\n"
    "  --delta D          LAYERED: single-point threshold, normalised scalar units (default 1/1024)\n"
    "  --threads T,...    OpenMP threads (default 0: all cores)\n"
    "  --seed S           first seed (default 1); trial i uses S + i for sampling and pre-generation\n"
    "  --trials T         repetitions with different seeds (default 1)\n"
    "  --repeat R         repeat level (default 144)\n"
    "  --resolution P     image resolution: particle side l = D / P (default 512)\n"
    "  --unit-distance U  scalar opacity unit distance (default D / cbrt(cells), as ParaView)\n"
    "  --tf FILE.json     opacity from a ParaView preset (\"Points\": x, alpha, midpoint, sharpness);\n"
    "                     its range is its first and last x\n"
    "  --peak-width W     without --tf: the default TF, a triangular opacity peak of alpha 0.5\n"
    "                     and full width W of the data range at its centre (default 0.01)\n"
    "  --table-resolution T  uniform intervals of the density table (default 256)\n"
    "  --count-only       the counting pass alone (no particles): integration time and accuracy\n"
    "  --thinning         leave out the cells whose bound says they make nothing (pbvr_params.thinning)\n"
    "  --no-index         sample without the mesh's index (pbvr_mesh.h): every cell's values are\n"
    "                     read to cull it, and cell keys hash the points each time\n"
    "  --reference R      the exact column: quadrature (independent long-double quadrature, about\n"
    "                     8 us per cell per core) or exact (EXACT's own integral); default\n"
    "                     quadrature up to 2,000,000 cells, exact above\n"
    "  --dataset NAME     the name in the dataset column\n"
    "  --view-box X0,X1,Y0,Y1,Z0,Z1  sample only the cells not wholly outside this box, given\n"
    "                     as fractions of the mesh's bounding box (view planes, pbvr_sampler.h)\n"
    "\n"
    "columns: dataset,cells,method,pregen,samples,threads,seconds,pregen_seconds,particles,\n"
    "         estimate,exact,rel_error,seed,repeat,resolution,delta,cells_delta,cells_shortage,\n"
    "         rejection_fallbacks,reference,index_seconds,cells_culled,cells_outside_view,\n"
    "         cells_thinned,hierarchy_estimate,hierarchy_seconds\n"
    "  index_seconds: building the mesh's index (point keys, cell ranges), once per mesh,\n"
    "                 outside `seconds`; 0 with --no-index\n"
    "  cells_thinned: cells thinning left out; hierarchy_estimate, hierarchy_seconds: the\n"
    "                 node summaries' Σ R Ê (pbvr_hierarchy.h) and its time (binning excluded),\n"
    "                 with the index\n");
}

static int parse_list(const char* arg, double* out)
{
  int n = 0;
  char* copy = strdup(arg);
  for (char* tok = strtok(copy, ","); tok && n < MAX_LIST; tok = strtok(NULL, ","))
    out[n++] = atof(tok);
  free(copy);
  return n;
}

typedef struct mesh_data
{
  pbvr_mesh mesh;
  char name[256];
  double diagonal;
  double lo[3], hi[3]; /* the points' bounding box */
  double range[2];
  pbvr_synthetic synthetic;
#ifdef PBVR_BENCH_HAVE_VTK
  pbvr_bench_mesh file;
#endif
  double tet_points[12], tet_values[4];
  int64_t tet_ids[4];
} mesh_data;

static void bounds_and_range(mesh_data* d)
{
  double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
  d->range[0] = INFINITY;
  d->range[1] = -INFINITY;
  const pbvr_mesh* m = &d->mesh;
  for (size_t i = 0; i < m->npoints; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      double v = m->points_type == PBVR_FLOAT64 ? ((const double*)m->points)[3 * i + c]
                                                : ((const float*)m->points)[3 * i + c];
      lo[c] = v < lo[c] ? v : lo[c];
      hi[c] = v > hi[c] ? v : hi[c];
    }
    double s = m->scalars_type == PBVR_FLOAT64 ? ((const double*)m->scalars)[i]
                                               : ((const float*)m->scalars)[i];
    if (isfinite(s))
    {
      d->range[0] = s < d->range[0] ? s : d->range[0];
      d->range[1] = s > d->range[1] ? s : d->range[1];
    }
  }
  d->diagonal = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
    (hi[2] - lo[2]) * (hi[2] - lo[2]));
  memcpy(d->lo, lo, sizeof lo);
  memcpy(d->hi, hi, sizeof hi);
}

static const char* base_name(const char* path)
{
  const char* slash = strrchr(path, '/');
  return slash ? slash + 1 : path;
}

int main(int argc, char** argv)
{
  const char* input = NULL;
  const char* array = NULL;
  const char* tf_path = NULL;
  const char* dataset = NULL;
  int synthetic = 0, single_tet = 0, trials = 1, repeat = 144, table_resolution = 256;
  double tet_points[MAX_LIST], tet_values[MAX_LIST];
  int have_tet_points = 0, have_tet_values = 0;
  int count_only = 0, header = 1, use_index = 1, use_view = 0, thinning = 0;
  double view_box[MAX_LIST] = { 0, 1, 0, 1, 0, 1 }, planes[24];
  const char* reference = NULL;
  pbvr_field field = PBVR_FIELD_MARSCHNER_LOBB;
  double methods[MAX_LIST], pregens[MAX_LIST] = { 100000 }, samples[MAX_LIST] = { 64 },
                            threads[MAX_LIST] = { 0 };
  int nmethods = 0, npregens = 1, nsamples = 1, nthreads = 1;
  double delta = 1.0 / 1024.0, resolution = 512.0, unit_distance = 0.0, peak_width = 0.01;
  unsigned long long seed = 1;

  for (int i = 1; i < argc; ++i)
  {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
#define NEED_VALUE                                                                                  \
  if (!v)                                                                                           \
  {                                                                                                 \
    fprintf(stderr, "pbvr-bench: %s needs a value\n", a);                                           \
    return 2;                                                                                       \
  }                                                                                                 \
  ++i
    if (!strcmp(a, "--help") || !strcmp(a, "-h"))
    {
      usage(stdout);
      return 0;
    }
    else if (!strcmp(a, "--input"))
    {
      NEED_VALUE;
      input = v;
    }
    else if (!strcmp(a, "--array"))
    {
      NEED_VALUE;
      array = v;
    }
    else if (!strcmp(a, "--synthetic"))
    {
      NEED_VALUE;
      synthetic = atoi(v);
    }
    else if (!strcmp(a, "--tet"))
      single_tet = 1;
    else if (!strcmp(a, "--tet-points") && v)
    {
      single_tet = 1;
      if (parse_list(v, tet_points) != 12)
      {
        fprintf(stderr, "pbvr-bench: --tet-points needs 12 numbers\n");
        return 2;
      }
      have_tet_points = 1;
      ++i;
    }
    else if (!strcmp(a, "--tet-values") && v)
    {
      single_tet = 1;
      if (parse_list(v, tet_values) != 4)
      {
        fprintf(stderr, "pbvr-bench: --tet-values needs 4 numbers\n");
        return 2;
      }
      have_tet_values = 1;
      ++i;
    }
    else if (!strcmp(a, "--field"))
    {
      NEED_VALUE;
      if (!strcmp(v, "distance"))
        field = PBVR_FIELD_DISTANCE;
      else if (!strcmp(v, "marschner-lobb"))
        field = PBVR_FIELD_MARSCHNER_LOBB;
      else
      {
        fprintf(stderr, "pbvr-bench: unknown field %s\n", v);
        return 2;
      }
    }
    else if (!strcmp(a, "--method"))
    {
      NEED_VALUE;
      char* copy = strdup(v);
      for (char* tok = strtok(copy, ","); tok && nmethods < MAX_LIST; tok = strtok(NULL, ","))
      {
        int m = pbvr_method_from_name(tok); /* the keys of pbvr_method.h */
        if (m < 0)
        {
          fprintf(stderr, "pbvr-bench: unknown method %s\n", tok);
          return 2;
        }
        methods[nmethods++] = m;
      }
      free(copy);
    }
    else if (!strcmp(a, "--pregen"))
    {
      NEED_VALUE;
      npregens = parse_list(v, pregens);
    }
    else if (!strcmp(a, "--samples"))
    {
      NEED_VALUE;
      nsamples = parse_list(v, samples);
    }
    else if (!strcmp(a, "--threads"))
    {
      NEED_VALUE;
      nthreads = parse_list(v, threads);
    }
    else if (!strcmp(a, "--delta"))
    {
      NEED_VALUE;
      delta = atof(v);
    }
    else if (!strcmp(a, "--seed"))
    {
      NEED_VALUE;
      seed = strtoull(v, NULL, 10);
    }
    else if (!strcmp(a, "--trials"))
    {
      NEED_VALUE;
      trials = atoi(v);
    }
    else if (!strcmp(a, "--repeat"))
    {
      NEED_VALUE;
      repeat = atoi(v);
    }
    else if (!strcmp(a, "--resolution"))
    {
      NEED_VALUE;
      resolution = atof(v);
    }
    else if (!strcmp(a, "--unit-distance"))
    {
      NEED_VALUE;
      unit_distance = atof(v);
    }
    else if (!strcmp(a, "--tf"))
    {
      NEED_VALUE;
      tf_path = v;
    }
    else if (!strcmp(a, "--peak-width"))
    {
      NEED_VALUE;
      peak_width = atof(v);
    }
    else if (!strcmp(a, "--table-resolution"))
    {
      NEED_VALUE;
      table_resolution = atoi(v);
    }
    else if (!strcmp(a, "--dataset"))
    {
      NEED_VALUE;
      dataset = v;
    }
    else if (!strcmp(a, "--reference"))
    {
      NEED_VALUE;
      if (strcmp(v, "quadrature") && strcmp(v, "exact"))
      {
        fprintf(stderr, "pbvr-bench: --reference is quadrature or exact\n");
        return 2;
      }
      reference = v;
    }
    else if (!strcmp(a, "--view-box") && v)
    {
      if (parse_list(v, view_box) != 6)
      {
        fprintf(stderr, "pbvr-bench: --view-box takes 6 fractions\n");
        return 2;
      }
      use_view = 1;
      ++i;
    }
    else if (!strcmp(a, "--count-only"))
      count_only = 1;
    else if (!strcmp(a, "--no-index"))
      use_index = 0;
    else if (!strcmp(a, "--thinning"))
      thinning = 1;
    else if (!strcmp(a, "--no-header"))
      header = 0;
    else
    {
      fprintf(stderr, "pbvr-bench: unknown argument %s\n", a);
      usage(stderr);
      return 2;
    }
#undef NEED_VALUE
  }
  if ((input != NULL) + (synthetic > 0) + single_tet != 1 || nmethods == 0)
  {
    fprintf(stderr, "pbvr-bench: give one of --input, --synthetic, --tet, and --method\n");
    usage(stderr);
    return 2;
  }
  if (trials < 1 || repeat < 1 || repeat > 65535 || !(resolution > 0.0) || !(peak_width > 0.0) ||
    table_resolution < 1 || npregens < 1 || nsamples < 1 || nthreads < 1)
  {
    fprintf(stderr, "pbvr-bench: a parameter is out of range (see --help)\n");
    return 2;
  }

  /* The mesh. */
  mesh_data d;
  memset(&d, 0, sizeof(d));
  if (synthetic > 0)
  {
    if (pbvr_synthetic_make(&d.synthetic, synthetic, field) != 0)
    {
      fprintf(stderr, "pbvr-bench: out of memory for %d^3 cubes\n", synthetic);
      return 1;
    }
    d.mesh = (pbvr_mesh){ d.synthetic.npoints, d.synthetic.ncells, d.synthetic.points,
      PBVR_FLOAT32, d.synthetic.scalars, PBVR_FLOAT32, d.synthetic.tets, NULL, NULL };
    snprintf(d.name, sizeof(d.name), "synthetic-%s-%d",
      field == PBVR_FIELD_DISTANCE ? "distance" : "ml", synthetic);
  }
  else if (single_tet)
  {
    const double p[12] = { 0, 0, 0, 1, 0.1, 0, 0.2, 1, 0.1, 0.1, 0.3, 1 };
    const double s[4] = { 0.0, 0.35, 0.8, 1.0 };
    memcpy(d.tet_points, have_tet_points ? tet_points : p, sizeof(p));
    memcpy(d.tet_values, have_tet_values ? tet_values : s, sizeof(s));
    for (int k = 0; k < 4; ++k)
      d.tet_ids[k] = k;
    d.mesh = (pbvr_mesh){ 4, 1, d.tet_points, PBVR_FLOAT64, d.tet_values, PBVR_FLOAT64,
      d.tet_ids, NULL, NULL };
    snprintf(d.name, sizeof(d.name), "tet");
  }
  else
  {
#ifdef PBVR_BENCH_HAVE_VTK
    char err[512];
    if (pbvr_bench_read(input, array, &d.file, err, sizeof(err)) != 0)
    {
      fprintf(stderr, "pbvr-bench: %s\n", err);
      return 1;
    }
    if (d.file.skipped)
      fprintf(stderr, "pbvr-bench: %s: %zu cells that are not linear tetrahedra skipped\n", input,
        d.file.skipped);
    d.mesh = (pbvr_mesh){ d.file.npoints, d.file.ncells, d.file.points, PBVR_FLOAT64,
      d.file.scalars, PBVR_FLOAT64, d.file.tets, NULL, NULL };
    snprintf(d.name, sizeof(d.name), "%s", base_name(input));
#else
    fprintf(stderr, "pbvr-bench: built without ParaView's VTK: --input is not available\n");
    return 1;
#endif
  }
  if (dataset)
    snprintf(d.name, sizeof(d.name), "%s", dataset);
  bounds_and_range(&d);
  /* The view box's six planes, inside >= 0. */
  for (int k = 0; k < 3; ++k)
  {
    const double x0 = d.lo[k] + view_box[2 * k] * (d.hi[k] - d.lo[k]);
    const double x1 = d.lo[k] + view_box[2 * k + 1] * (d.hi[k] - d.lo[k]);
    double* lower = planes + 8 * k;
    double* upper = lower + 4;
    memset(lower, 0, 8 * sizeof(double));
    lower[k] = 1.0;
    lower[3] = -x0;
    upper[k] = -1.0;
    upper[3] = x1;
  }
  if (single_tet)
    d.diagonal = sqrt(3.0); /* the particle size of a unit-box scene */

  /* The transfer function. */
  double *tf_x = NULL, *tf_a = NULL;
  int tf_n;
  double range_min, range_max;
  if (tf_path)
  {
    char err[512];
    tf_n = pbvr_tf_json_read(tf_path, &tf_x, &tf_a, err, sizeof(err));
    if (tf_n < 0)
    {
      fprintf(stderr, "pbvr-bench: %s\n", err);
      return 1;
    }
    range_min = tf_x[0];
    range_max = tf_x[tf_n - 1];
  }
  else
  {
    range_min = d.range[0];
    range_max = d.range[1];
    double w = range_max - range_min, c = 0.5 * (range_min + range_max);
    tf_n = 5;
    tf_x = malloc(sizeof(double) * 5);
    tf_a = malloc(sizeof(double) * 5);
    double xs[5] = { range_min, c - 0.5 * peak_width * w, c, c + 0.5 * peak_width * w, range_max };
    double as[5] = { 0.0, 0.0, 0.5, 0.0, 0.0 };
    memcpy(tf_x, xs, sizeof(xs));
    memcpy(tf_a, as, sizeof(as));
  }
  double l = d.diagonal / resolution;
  double u = unit_distance > 0.0 ? unit_distance : d.diagonal / cbrt((double)d.mesh.ncells);
  pbvr_density_table table;
  int err = pbvr_density_build(&table, tf_x, tf_a, tf_n, range_min, range_max, u, l,
    table_resolution);
  if (err != PBVR_OK)
  {
    fprintf(stderr, "pbvr-bench: the transfer function is not usable: %s\n", pbvr_strerror(err));
    return 1;
  }

  /* The reference: an independent long-double quadrature of the same table
   * (geometric cross-section areas, Gauss-Legendre), not EXACT's formula;
   * or, for big meshes, EXACT's own integral. */
  if (!reference)
    reference = d.mesh.ncells <= 2000000 ? "quadrature" : "exact";
  double exact;
  if (!strcmp(reference, "quadrature"))
    exact = (double)pbvr_ref_mesh_count(&table, &d.mesh, repeat);
  else
  {
    pbvr_params ref;
    pbvr_params_default(&ref);
    ref.repeat_level = repeat;
    pbvr_stats ref_stats;
    err = pbvr_count(&d.mesh, &table, &ref, &ref_stats);
    if (err != PBVR_OK)
    {
      fprintf(stderr, "pbvr-bench: %s\n", pbvr_strerror(err));
      return 1;
    }
    exact = ref_stats.estimate;
  }

  /* The mesh's index, built once as the filter keeps it between runs. */
  pbvr_mesh_index index;
  double index_seconds = 0.0;
  if (use_index)
  {
    double t0 = omp_get_wtime();
    err = pbvr_mesh_index_build(&index, &d.mesh, 0);
    index_seconds = omp_get_wtime() - t0;
    if (err != PBVR_OK)
    {
      fprintf(stderr, "pbvr-bench: the mesh's index: %s\n", pbvr_strerror(err));
      return 1;
    }
    d.mesh.index = &index;
  }

  if (header)
    printf("dataset,cells,method,pregen,samples,threads,seconds,pregen_seconds,particles,"
           "estimate,exact,rel_error,seed,repeat,resolution,delta,cells_delta,cells_shortage,"
           "rejection_fallbacks,reference,index_seconds,cells_culled,cells_outside_view,"
           "cells_thinned,hierarchy_estimate,hierarchy_seconds\n");
  for (int mi = 0; mi < nmethods; ++mi)
  {
    const pbvr_method method = (pbvr_method)methods[mi];
    /* layered-paper: the paper's layered sampling, with the paper's box */
    const int paper = method == PBVR_LAYERED_PAPER;
    const int layered = method == PBVR_LAYERED || paper;
    const char* name = pbvr_method_name(method);
    int nN = layered ? npregens : 1;
    int nK = method == PBVR_MONTECARLO ? nsamples : 1;
    for (int ni = 0; ni < nN; ++ni)
      for (int ki = 0; ki < nK; ++ki)
        for (int ti = 0; ti < nthreads; ++ti)
          for (int trial = 0; trial < trials; ++trial)
          {
            unsigned long long s = seed + (unsigned long long)trial;
            size_t N = layered ? (size_t)pregens[ni] : 0;
            int K = method == PBVR_MONTECARLO ? (int)samples[ki] : 0;
            pbvr_pregen pre;
            memset(&pre, 0, sizeof(pre));
            double pregen_seconds = 0.0;
            if (layered)
            {
              double t0 = omp_get_wtime();
              err = paper ? pbvr_pregen_make(&pre, &table, N, s)
                          : pbvr_pregen_make_covering(&pre, &table, d.range[0], d.range[1], N, s);
              pregen_seconds = omp_get_wtime() - t0;
              if (err != PBVR_OK)
              {
                fprintf(stderr, "pbvr-bench: pre-generation: %s\n", pbvr_strerror(err));
                return 1;
              }
            }
            pbvr_params p;
            pbvr_params_default(&p);
            p.method = method;
            p.repeat_level = repeat;
            p.seed = s;
            p.delta = delta;
            p.pregen = &pre;
            p.samples = K > 0 ? K : 1;
            p.threads = (int)threads[ti];
            if (use_view)
            {
              p.view_planes = planes;
              p.view_plane_count = 6;
            }
            p.thinning = thinning;
            double hierarchy_estimate = 0.0, hierarchy_seconds = 0.0;
            if (use_index && pbvr_hierarchy_bin(&index, d.range[0], d.range[1], p.threads) == PBVR_OK)
            {
              const double th = omp_get_wtime();
              pbvr_hierarchy_estimate(&d.mesh, &table, &p, &hierarchy_estimate);
              hierarchy_seconds = omp_get_wtime() - th;
            }
            pbvr_stats st;
            pbvr_particles out;
            double t0 = omp_get_wtime();
            err = count_only ? pbvr_count(&d.mesh, &table, &p, &st)
                             : pbvr_sample(&d.mesh, &table, &p, &out, &st);
            double seconds = omp_get_wtime() - t0;
            if (err != PBVR_OK)
            {
              fprintf(stderr, "pbvr-bench: %s: %s\n", name, pbvr_strerror(err));
              return 1;
            }
            if (!count_only)
              pbvr_particles_free(&out);
            int used_threads = p.threads > 0 ? p.threads : omp_get_max_threads();
            double rel = exact > 0.0 ? fabs(st.estimate - exact) / exact : 0.0;
            printf("%s,%zu,%s,%zu,%d,%d,%.6g,%.6g,%zu,%.10g,%.10g,%.6g,%llu,%d,%g,%g,%zu,%zu,%zu,%s,%.6g,%zu,%zu,%zu,%.10g,%.6g\n",
              d.name, d.mesh.ncells, name, N, K, used_threads, seconds,
              pregen_seconds, st.particles, st.estimate, exact, rel, s, repeat, resolution,
              layered ? delta : 0.0, st.cells_delta, st.cells_shortage,
              st.rejection_fallbacks, reference, index_seconds, st.cells_culled,
              st.cells_outside_view, st.cells_thinned, hierarchy_estimate, hierarchy_seconds);
            fflush(stdout);
            pbvr_pregen_free(&pre);
          }
  }
  if (use_index)
    pbvr_mesh_index_free(&index);
  pbvr_density_free(&table);
  free(tf_x);
  free(tf_a);
  if (synthetic > 0)
    pbvr_synthetic_free(&d.synthetic);
#ifdef PBVR_BENCH_HAVE_VTK
  if (input)
    pbvr_bench_mesh_free(&d.file);
#endif
  return 0;
}

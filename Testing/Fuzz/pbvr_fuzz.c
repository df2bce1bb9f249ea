/* A libFuzzer target on the sampling core: up to four tetrahedra, their
 * values, a transfer function and the sampler's parameters, all from the
 * fuzzer's bytes, sampled by every method; then the invariants:
 *  - the run returns PBVR_OK, or PBVR_ERR_TOO_MANY over the limit here
 *    (20,000 particles), or an error the input explains (a table or
 *    pre-generation refused);
 *  - the estimate is finite and not negative, and the count is within one
 *    particle per cell of it (each cell rounds R n down or up);
 *  - every particle lies in one of the cells (barycentric coordinates above
 *    -1e-4 less the float32 rounding of its position over the cell's
 *    thinnest height, or for cells too thin for those to mean anything,
 *    inside the cells' bounding box widened by float rounding), its value between the
 *    smallest and largest cell value (widened the same way), its pass below
 *    R, the pass offsets bounding each pass.
 * Bytes are read as bounded numbers mostly, and sometimes as raw doubles, so
 * NaN, infinities, huge and tiny values come up.
 *
 * Built by run_fuzzer.sh with clang -fsanitize=fuzzer,address,undefined;
 * with -DPBVR_FUZZ_REPLAY it has a main() that runs the files given on the
 * command line, which is how ctest replays the regression inputs
 * (Testing/Fuzz/regressions) under gcc.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_layered.h"
#include "pbvr_sampler.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct bytes
{
  const uint8_t* p;
  size_t n;
} bytes;

static uint64_t take(bytes* b, int k)
{
  uint64_t v = 0;
  for (int i = 0; i < k; ++i)
  {
    v = (v << 8) | (b->n ? *b->p : 0);
    if (b->n)
      ++b->p, --b->n;
  }
  return v;
}

/* A number in [lo, hi] from two bytes, or (one time in 16) a raw double. */
static double number(bytes* b, double lo, double hi)
{
  uint64_t tag = take(b, 1);
  if ((tag & 15) == 15)
  {
    uint64_t bits = take(b, 8);
    double d;
    memcpy(&d, &bits, sizeof(d));
    return d;
  }
  return lo + (hi - lo) * (double)take(b, 2) / 65535.0;
}

#define FUZZ_FAIL(...)                                                                             \
  do                                                                                               \
  {                                                                                                \
    fprintf(stderr, "pbvr_fuzz: " __VA_ARGS__);                                                    \
    fprintf(stderr, "\n");                                                                         \
    abort();                                                                                       \
  } while (0)

static void check_run(const pbvr_mesh* mesh, const double* pts, const double* S,
  const pbvr_density_table* table, pbvr_params* p)
{
  pbvr_particles out;
  pbvr_stats st;
  int err = pbvr_sample(mesh, table, p, &out, &st);
  if (err == PBVR_ERR_TOO_MANY)
    return;
  if (err != PBVR_OK)
    FUZZ_FAIL("%s: unexpected error %d (%s)", pbvr_method_name(p->method), err, pbvr_strerror(err));
  const size_t nc = mesh->ncells;
  if (!isfinite(st.estimate) || st.estimate < 0.0)
    FUZZ_FAIL("%s: estimate %g", pbvr_method_name(p->method), st.estimate);
  if (out.count != st.particles ||
    fabs((double)out.count - st.estimate) > (double)nc + 1e-9 * st.estimate)
    FUZZ_FAIL("%s: %zu particles for an estimate of %.17g over %zu cells", pbvr_method_name(p->method),
      out.count, st.estimate, nc);
  double smin = INFINITY, smax = -INFINITY, lo[3], hi[3], scale = 0.0;
  for (int k = 0; k < 3; ++k)
    lo[k] = INFINITY, hi[k] = -INFINITY;
  for (size_t i = 0; i < 4 * nc; ++i)
  {
    smin = fmin(smin, S[i]);
    smax = fmax(smax, S[i]);
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = fmin(lo[k], pts[3 * i + k]);
      hi[k] = fmax(hi[k], pts[3 * i + k]);
      scale = fmax(scale, fabs(pts[3 * i + k]));
    }
  }
  const double stol = 1e-5 * (fabs(smin) + fabs(smax)) + 1e-5 * (smax - smin) + 1e-30;
  const double xtol = 1e-6 * scale + 1e-30;
  for (size_t i = 0; i < out.count; ++i)
  {
    double x[3] = { out.xyz[3 * i], out.xyz[3 * i + 1], out.xyz[3 * i + 2] };
    if (out.pass[i] >= p->repeat_level)
      FUZZ_FAIL("particle %zu: pass %u of R = %d", i, out.pass[i], p->repeat_level);
    if (!(out.scalar[i] >= smin - stol && out.scalar[i] <= smax + stol))
      FUZZ_FAIL("%s particle %zu: value %.9g outside [%.9g, %.9g]", pbvr_method_name(p->method), i,
        out.scalar[i], smin, smax);
    int inside = 0;
    double worst = -INFINITY, worst_det = 0.0;
    for (int k = 0; k < 3; ++k)
      if (!(x[k] >= lo[k] - xtol && x[k] <= hi[k] + xtol))
        FUZZ_FAIL("%s particle %zu: outside the cells' bounds", pbvr_method_name(p->method), i);
    for (size_t c = 0; c < nc && !inside; ++c)
    {
      const double* v = pts + 12 * c;
      double e[3][3], d[3];
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
          e[r][k] = v[3 * (r + 1) + k] - v[k];
      for (int k = 0; k < 3; ++k)
        d[k] = x[k] - v[k];
      double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
        e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
      double len = 0.0;
      for (int r = 0; r < 3; ++r)
        len = fmax(len, sqrt(e[r][0] * e[r][0] + e[r][1] * e[r][1] + e[r][2] * e[r][2]));
      if (!(fabs(det) > 1e-6 * len * len * len)) /* too thin for barycentric coordinates */
      {
        inside = 1; /* the bounds test above is what holds */
        break;
      }
      /* Cramer: d = b1 e1 + b2 e2 + b3 e3. */
      double b[3];
      for (int r = 0; r < 3; ++r)
      {
        double m[3][3];
        memcpy(m, e, sizeof(m));
        for (int k = 0; k < 3; ++k)
          m[r][k] = d[k];
        b[r] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) / det;
      }
      /* The particle is stored in float32: a rounding of FLT_EPSILON scale
       * moves it by that over the cell's thinnest height |det| / len^2. */
      const double tol = 1e-4 + 4.0 * FLT_EPSILON * scale * len * len / fabs(det);
      double bmin = fmin(fmin(b[0], b[1]), fmin(b[2], 1.0 - b[0] - b[1] - b[2]));
      if (bmin > worst)
        worst = bmin, worst_det = det / (len * len * len);
      inside = bmin >= -tol;
    }
    if (!inside)
      FUZZ_FAIL("%s particle %zu (%.9g, %.9g, %.9g) is in none of the %zu cells (best barycentric "
                "%.3g, relative volume %.3g)",
        pbvr_method_name(p->method), i, x[0], x[1], x[2], nc, worst, worst_det);
  }
  if (out.pass_offsets)
    for (int r = 0; r < p->repeat_level; ++r)
      for (size_t i = out.pass_offsets[r]; i < out.pass_offsets[r + 1]; ++i)
        if (out.pass[i] != r)
          FUZZ_FAIL("particle %zu of pass slice %d has pass %u", i, r, out.pass[i]);
  pbvr_particles_free(&out);
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  bytes b = { data, size };
  const size_t nc = 1 + take(&b, 1) % 4;
  double pts[48], S[16];
  int64_t tets[16];
  const double offset = (take(&b, 1) & 1) ? number(&b, -1e7, 1e7) : 0.0;
  const double extent = pow(10.0, number(&b, -8.0, 4.0));
  for (size_t i = 0; i < 4 * nc; ++i)
  {
    for (int k = 0; k < 3; ++k)
      pts[3 * i + k] = offset + extent * number(&b, -1.0, 1.0);
    S[i] = number(&b, -2.0, 2.0);
    tets[i] = (int64_t)i;
  }
  /* The TF: 2 to 9 points, x sorted over its range, α in [0, 1]. */
  int np = 2 + (int)(take(&b, 1) % 8);
  double x[9], a[9];
  double range_min = number(&b, -2.0, 1.0), width = pow(10.0, number(&b, -12.0, 1.0));
  for (int i = 0; i < np; ++i)
  {
    x[i] = range_min + width * (double)i / (np - 1) + (i > 0 && i < np - 1 ? 0.0 : 0.0);
    a[i] = (take(&b, 1) % 5 == 0) ? 0.0 : number(&b, 0.0, 1.0);
  }
  if ((take(&b, 1) & 3) == 0 && np > 2) /* a step: two points at one x */
    x[1] = x[2];
  const double u = pow(10.0, number(&b, -3.0, 1.0)) * extent;
  const double l = pow(10.0, number(&b, -3.0, 0.0)) * extent;
  const int resolution = 1 + (int)(take(&b, 1) % 64);
  pbvr_density_table table;
  if (pbvr_density_build(&table, x, a, np, x[0], x[np - 1], u, l, resolution) != PBVR_OK)
    return 0;

  pbvr_mesh mesh = { 4 * nc, nc, pts, PBVR_FLOAT64, S, PBVR_FLOAT64, tets, NULL, NULL };
  pbvr_mesh_index index;
  const int use_index = (int)(take(&b, 1) & 1);
  if (use_index && pbvr_mesh_index_build(&index, &mesh, 1) == PBVR_OK)
    mesh.index = &index;
  pbvr_params p;
  pbvr_params_default(&p);
  p.repeat_level = 1 + (int)(take(&b, 1) % 8);
  p.seed = take(&b, 2);
  p.delta = pow(10.0, number(&b, -12.0, -1.0));
  p.samples = 1 + (int)(take(&b, 1) % 32);
  p.threads = 1;
  p.max_particles = 20000;
  p.order = (take(&b, 1) & 1) ? PBVR_ORDER_CELL : PBVR_ORDER_PASS;
  p.compute_normals = 1;
  pbvr_pregen pre;
  int have_pregen = pbvr_pregen_make(&pre, &table, 64 + take(&b, 1) * 8, p.seed) == PBVR_OK;
  p.pregen = have_pregen ? &pre : NULL;
  for (int m = 0; m < PBVR_METHOD_COUNT; ++m)
  {
    p.method = (pbvr_method)m;
    if ((m == PBVR_LAYERED || m == PBVR_LAYERED_PAPER) && !have_pregen)
      continue;
    /* Keep the work bounded: the counting pass alone first. */
    pbvr_stats st;
    int err = pbvr_count(&mesh, &table, &p, &st);
    if (!(p.delta >= 0.0)) /* a raw NaN or negative δ: refused, and nothing else */
    {
      if (err != PBVR_ERR_ARGUMENT)
        FUZZ_FAIL("δ = %g was not refused (%d)", p.delta, err);
      break;
    }
    if (err == PBVR_ERR_TOO_MANY || (err == PBVR_OK && st.particles > p.max_particles))
      continue;
    if (err != PBVR_OK)
      FUZZ_FAIL("%s: counting failed with %d (%s)", pbvr_method_name(p.method), err, pbvr_strerror(err));
    check_run(&mesh, pts, S, &table, &p);
  }
  if (have_pregen)
    pbvr_pregen_free(&pre);
  if (mesh.index)
    pbvr_mesh_index_free(&index);
  pbvr_density_free(&table);
  return 0;
}

#ifdef PBVR_FUZZ_REPLAY
int main(int argc, char** argv)
{
  for (int i = 1; i < argc; ++i)
  {
    FILE* f = fopen(argv[i], "rb");
    if (!f)
    {
      fprintf(stderr, "pbvr_fuzz: cannot read %s\n", argv[i]);
      return 1;
    }
    static uint8_t buf[1 << 16];
    size_t n = fread(buf, 1, sizeof(buf), f);
    fclose(f);
    LLVMFuzzerTestOneInput(buf, n);
  }
  printf("%d inputs replayed, every invariant held\n", argc - 1);
  return 0;
}
#endif

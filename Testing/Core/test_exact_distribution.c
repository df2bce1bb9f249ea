/* EXACT's particles follow the target density ρ(s(x)) on a synthetic mesh
 * (Marschner-Lobb, n = 6: 1296 cells; a TF with a peak and a ramp;
 * R = 16; fixed seed).
 *
 * - Per-cell counts: each pass's count of cell c is floor(n_c) or
 *   floor(n_c) + 1, with n_c the exact count, and the number of ones over
 *   all cells and passes matches R Σ frac(n_c) within 4 sigma
 *   (sigma² = R Σ f (1 - f)).
 * - Each particle is inside its tet (barycentric >= -1e-6: float
 *   positions), and its scalar is the field interpolated at its position to
 *   float rounding; its normal is -g/|g|.
 * - Distribution: the Rosenblatt transform of each particle, with the
 *   reference of pbvr_test_reference.h: u1 = F_c(s), the CDF of ρ A within
 *   its cell (geometric areas, Gauss-Legendre); u2 = the fraction of the
 *   cross-section's area at level s on the low side of the particle along a
 *   fixed direction in the plane; u3 = its position along the chord of the
 *   section through it. Under the target density u1, u2 and u3 are
 *   U(0, 1). Each pooled set passes a Kolmogorov-Smirnov test at
 *   significance 0.001 (critical value 1.9495 / sqrt(n)).
 * - Passes: a chi-square test of the 16 pass counts against uniform, 15
 *   degrees of freedom, critical value 37.70 at 0.001.
 * - The whole run's particles are the concatenation of the cells' own.
 * - pbvr_exact_draw called directly on one cell (double positions, 50k
 *   draws each) with the piece found by search (9 pieces: linear search;
 *   457: binary search) and by the alias table: inside, s consistent with
 *   the position, and u1, u2, u3 pass the same KS tests; the alias table's
 *   implied probabilities equal the pieces' shares to 1e-12.
 * - LAYERED's independent mode on one cell with N = 100 pre-generated
 *   particles and R = 30000 passes: each pass picks from its own shifted
 *   box, so the particles follow the target density too (u1, u2, u3 pass
 *   the KS test), although about 15 pre-generated particles fall in the
 *   cell; the paper's mode, every pass picking from those same 15, fails
 *   the test of u1 (the control).
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_exact.h"
#include "pbvr_layered.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"
#include "pbvr_test_mesh.h"
#include "pbvr_reference.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* The section at level s in 2D coordinates (a, b) of the basis ea, eb,
 * ordered counter-clockwise; returns the number of points. */
static int section_2d(const pbvr_ref_tet* r, ld s, const ld ea[3], const ld eb[3], ld P[4][2])
{
  ld pts[4][3];
  int np = pbvr_ref_section(r, s, pts);
  for (int i = 0; i < np; ++i)
  {
    P[i][0] = pts[i][0] * ea[0] + pts[i][1] * ea[1] + pts[i][2] * ea[2];
    P[i][1] = pts[i][0] * eb[0] + pts[i][1] * eb[1] + pts[i][2] * eb[2];
  }
  return np;
}

static ld shoelace(const ld (*P)[2], int n)
{
  long double a = 0.0L;
  for (int i = 0; i < n; ++i)
  {
    int j = (i + 1) % n;
    a += P[i][0] * P[j][1] - P[j][0] * P[i][1];
  }
  return 0.5L * fabsl(a);
}

/* Area of the part of the convex polygon with a <= a0 (Sutherland-Hodgman). */
static ld area_below(const ld (*P)[2], int n, ld a0)
{
  ld Q[8][2];
  int m = 0;
  for (int i = 0; i < n; ++i)
  {
    const ld* p = P[i];
    const ld* q = P[(i + 1) % n];
    int pin = p[0] <= a0, qin = q[0] <= a0;
    if (pin)
    {
      Q[m][0] = p[0];
      Q[m][1] = p[1];
      ++m;
    }
    if (pin != qin)
    {
      long double f = (a0 - p[0]) / (q[0] - p[0]);
      Q[m][0] = a0;
      Q[m][1] = p[1] + f * (q[1] - p[1]);
      ++m;
    }
  }
  return m >= 3 ? shoelace((const ld(*)[2])Q, m) : 0.0L;
}

/* The b range of the convex polygon on the line a = a0. */
static void chord(const ld (*P)[2], int n, ld a0, ld* bmin, ld* bmax)
{
  *bmin = INFINITY;
  *bmax = -INFINITY;
  for (int i = 0; i < n; ++i)
  {
    const ld* p = P[i];
    const ld* q = P[(i + 1) % n];
    long double lo = fminl(p[0], q[0]), hi = fmaxl(p[0], q[0]);
    if (a0 < lo || a0 > hi || hi == lo)
      continue;
    long double b = p[1] + (a0 - p[0]) / (q[0] - p[0]) * (q[1] - p[1]);
    *bmin = fminl(*bmin, b);
    *bmax = fmaxl(*bmax, b);
  }
}

static double clamp01(ld x)
{
  return x < 0.0L ? 0.0 : x > 1.0L ? 1.0 : (double)x;
}

/* One cell's reference: its long-double geometry, the CDF of ρ A in it
 * and a basis of its planes s = const. Initialised in place (cdf points at
 * r); freed with cell_reference_free. */
typedef struct cell_reference
{
  pbvr_ref_tet r;
  pbvr_ref_cdf cdf;
  ld ea[3], eb[3];
} cell_reference;

static void cell_reference_init(cell_reference* c, const pbvr_density_table* table,
  const double v[4][3], const double S[4])
{
  pbvr_ref_tet_init(&c->r, v, S, table->range_min, table->range_max);
  pbvr_ref_cdf_init(&c->cdf, table, &c->r);
  pbvr_ref_plane_basis(&c->r, c->ea, c->eb);
}

static void cell_reference_free(cell_reference* c)
{
  pbvr_ref_cdf_free(&c->cdf);
}

/* The Rosenblatt transform (u1, u2, u3) of an object-space position. */
static void rosenblatt(const cell_reference* c, const double xp[3], double u[3])
{
  const pbvr_ref_tet* r = &c->r;
  const pbvr_ref_cdf* cdf = &c->cdf;
  const ld* ea = c->ea;
  const ld* eb = c->eb;
  ld xl[3] = { xp[0], xp[1], xp[2] };
  long double s = r->t[0];
  for (int k = 0; k < 3; ++k)
    s += r->g[k] * (xl[k] - r->v[0][k]);
  u[0] = clamp01(pbvr_ref_cdf_eval(cdf, s));
  ld P[4][2];
  int np = section_2d(r, s, ea, eb, P);
  if (np < 3)
  {
    u[1] = u[2] = 0.5; /* at a vertex level: measure zero */
    return;
  }
  long double pa = xl[0] * ea[0] + xl[1] * ea[1] + xl[2] * ea[2];
  long double pb = xl[0] * eb[0] + xl[1] * eb[1] + xl[2] * eb[2];
  u[1] = clamp01(area_below((const ld(*)[2])P, np, pa) / shoelace((const ld(*)[2])P, np));
  ld bmin, bmax;
  chord((const ld(*)[2])P, np, pa, &bmin, &bmax);
  u[2] = bmax > bmin ? clamp01((pb - bmin) / (bmax - bmin)) : 0.5;
}

/* pbvr_exact_draw on one cell directly (double positions), with the piece
 * found by search (alias NULL) and by the alias table; tables with few
 * pieces (linear search) and many (binary search). The alias table's
 * implied probabilities are the pieces' shares to 1e-12. */
static void test_direct_draws(void)
{
  const double v[4][3] = { { 0.2, 0.1, 0.0 }, { 1.3, 0.2, 0.4 }, { 0.4, 1.1, 0.2 },
    { 0.6, 0.5, 1.2 } };
  const double S[4] = { 0.05, 0.62, 0.31, 0.93 };
  const double x[] = { 0.0, 0.4, 0.41, 0.42, 1.0 };
  const double a[] = { 0.05, 0.3, 0.9, 0.3, 0.6 };
  const int resolutions[2] = { 4, 512 };
  for (int ri = 0; ri < 2; ++ri)
  {
    pbvr_density_table table;
    CHECK_INT(pbvr_density_build(&table, x, a, 5, 0.0, 1.0, 1.0, 0.1, resolutions[ri]), PBVR_OK);
    pbvr_tet tet;
    pbvr_tet_setup(&tet, v, S, 0.0, 1.0);
    size_t maxp = pbvr_exact_max_pieces(&table);
    pbvr_exact_piece* pieces = malloc(sizeof(pbvr_exact_piece) * maxp);
    pbvr_exact_alias* alias = malloc(sizeof(pbvr_exact_alias) * maxp);
    uint32_t* work = malloc(sizeof(uint32_t) * 2 * maxp);
    size_t np = pbvr_exact_pieces(&table, &tet, pieces);
    CHECK(ri == 0 ? (np > 1 && np <= 48) : np > 48);
    pbvr_exact_alias_build(pieces, np, alias, work);
    double* implied = calloc(np, sizeof(double));
    for (size_t i = 0; i < np; ++i)
    {
      CHECK(alias[i].prob >= 0.0 && alias[i].prob <= 1.0 && alias[i].alias < np);
      implied[i] += alias[i].prob / (double)np;
      if (alias[i].alias < np)
        implied[alias[i].alias] += (1.0 - alias[i].prob) / (double)np;
    }
    for (size_t i = 0; i < np; ++i)
    {
      double share = (pieces[i].cum - (i ? pieces[i - 1].cum : 0.0)) / pieces[np - 1].cum;
      CHECK_NEAR(implied[i], share, 1e-12);
    }
    free(implied);
    cell_reference ref;
    cell_reference_init(&ref, &table, v, S);
    test_bary bary;
    test_bary_init(&bary, v);
    enum { ND = 50000 };
    double* u[3];
    for (int k = 0; k < 3; ++k)
      u[k] = malloc(sizeof(double) * ND);
    for (int use_alias = 0; use_alias < 2; ++use_alias)
    {
      pbvr_rng rng = pbvr_rng_make(77, (uint64_t)(10 * ri + use_alias), PBVR_STREAM_PLACE);
      size_t outside = 0, bad_s = 0;
      for (int n = 0; n < ND; ++n)
      {
        double xl[3], sv;
        pbvr_exact_draw(&tet, pieces, np, use_alias ? alias : NULL, &rng, xl, &sv);
        bad_s += !(fabs(sv - pbvr_tet_scalar(&tet, xl)) <= 1e-12);
        double xo[3] = { v[0][0] + xl[0], v[0][1] + xl[1], v[0][2] + xl[2] }, lam[4], uu[3];
        test_bary_eval(&bary, xo, lam);
        outside += fmin(fmin(lam[0], lam[1]), fmin(lam[2], lam[3])) < -1e-12;
        rosenblatt(&ref, xo, uu);
        for (int k = 0; k < 3; ++k)
          u[k][n] = uu[k];
      }
      CHECK_INT(outside, 0);
      CHECK_INT(bad_s, 0);
      const double crit = PBVR_KS_CRIT_0001 / sqrt((double)ND);
      for (int k = 0; k < 3; ++k)
      {
        double D = test_ks(u[k], ND, NULL);
        CHECK_MSG(D < crit, "direct draws, %zu pieces, alias %d: u%d KS D = %.5f >= %.5f", np,
          use_alias, k + 1, D, crit);
      }
    }
    printf("direct draws: %zu pieces, alias and search pass KS\n", np);
    for (int k = 0; k < 3; ++k)
      free(u[k]);
    cell_reference_free(&ref);
    free(pieces);
    free(alias);
    free(work);
    pbvr_density_free(&table);
  }
}

/* The Rosenblatt transforms of one run of LAYERED on a one-cell mesh;
 * returns the largest KS distance of the three, and the first's in *D1. */
static double layered_ks(pbvr_method method, double* D1, size_t* count)
{
  /* float-exact vertices and values: the core reads floats */
  const float pts[12] = { 0, 0, 0, 1, 0, 0, 0.25f, 1, 0, 0.5f, 0.5f, 1 };
  const float sv[4] = { 0.0f, 0.375f, 0.75f, 1.0f };
  const int64_t ids[4] = { 0, 1, 2, 3 };
  const double v[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0.25, 1, 0 }, { 0.5, 0.5, 1 } };
  const double S[4] = { 0.0, 0.375, 0.75, 1.0 };
  const double x[] = { 0.0, 0.3, 0.5, 0.8, 1.0 };
  const double a[] = { 0.05, 0.3, 0.9, 0.3, 0.6 };
  pbvr_mesh mesh = { 4, 1, pts, PBVR_FLOAT32, sv, PBVR_FLOAT32, ids, NULL, NULL, NULL, PBVR_FLOAT32 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 5, 0.0, 1.0, 1.0, 0.3, 64), PBVR_OK);
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 100, 5), PBVR_OK);
  pbvr_params p;
  pbvr_params_default(&p);
  p.method = method; /* PBVR_LAYERED or PBVR_LAYERED_PAPER */
  p.pregen = &pre;
  p.repeat_level = 30000;
  p.seed = 3;
  pbvr_particles out;
  pbvr_stats st;
  CHECK_INT(pbvr_sample(&mesh, &table, &p, &out, &st), PBVR_OK);
  cell_reference ref;
  cell_reference_init(&ref, &table, v, S);
  double* u[3];
  for (int k = 0; k < 3; ++k)
    u[k] = malloc(sizeof(double) * (out.count ? out.count : 1));
  for (size_t i = 0; i < out.count; ++i)
  {
    double xo[3] = { out.xyz[3 * i], out.xyz[3 * i + 1], out.xyz[3 * i + 2] }, uu[3];
    rosenblatt(&ref, xo, uu);
    for (int k = 0; k < 3; ++k)
      u[k][i] = uu[k];
  }
  double worst = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    double D = test_ks(u[k], out.count, NULL);
    if (k == 0)
      *D1 = D;
    worst = fmax(worst, D);
    free(u[k]);
  }
  *count = out.count;
  cell_reference_free(&ref);
  pbvr_particles_free(&out);
  pbvr_pregen_free(&pre);
  pbvr_density_free(&table);
  return worst;
}

static void test_layered_draws(void)
{
  double D1, D1_paper;
  size_t n, n_paper;
  double D = layered_ks(PBVR_LAYERED, &D1, &n);
  layered_ks(PBVR_LAYERED_PAPER, &D1_paper, &n_paper);
  const double crit = PBVR_KS_CRIT_0001 / sqrt((double)n);
  printf("LAYERED, one cell, N = 100, R = 30000: independent %zu particles, largest KS D %.5f "
         "(critical %.5f); paper's mode D(u1) %.5f\n", n, D, crit, D1_paper);
  CHECK(n > 10000);
  CHECK_MSG(D < crit, "independent mode: KS D = %.5f >= %.5f", D, crit);
  CHECK_MSG(D1_paper > PBVR_KS_CRIT_0001 / sqrt((double)n_paper),
    "the paper's mode passes u1's KS test (D = %.5f): the control does not tell", D1_paper);
}

int main(void)
{
  test_direct_draws();
  test_layered_draws();
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 6, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh mesh = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars,
    PBVR_FLOAT32, syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  /* A peak at 0.3 (width 0.06) and a ramp from 0.6 to 1. */
  const double x[] = { 0.0, 0.27, 0.3, 0.33, 0.6, 1.0 };
  const double a[] = { 0.0, 0.0, 0.8, 0.0, 0.0, 0.3 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 6, 0.0, 1.0, 1.0, 0.01, 64), PBVR_OK);
  const int R = 16;
  pbvr_params p;
  pbvr_params_default(&p);
  p.order = PBVR_ORDER_CELL; /* each cell's particles in one slice */
  p.method = PBVR_EXACT;
  p.repeat_level = R;
  p.seed = 20240601;
  p.threads = 2;
  p.compute_normals = 1;
  pbvr_particles out;
  pbvr_stats st;
  CHECK_INT(pbvr_sample(&mesh, &table, &p, &out, &st), PBVR_OK);
  printf("%zu cells, %zu particles, estimate %.1f\n", mesh.ncells, out.count, st.estimate);
  CHECK(out.count > 50000 && out.count < 500000);
  CHECK_INT(st.particles, out.count);

  /* Each cell alone: its count, and its particles equal the whole run's
   * slice. */
  size_t nc = mesh.ncells;
  size_t* counts = malloc(sizeof(size_t) * nc);
  size_t* offsets = malloc(sizeof(size_t) * (nc + 1));
  pbvr_params q = p;
  q.threads = 1;
  size_t off = 0, slice_mismatch = 0;
  double ones = 0.0, fsum = 0.0, fvar = 0.0, est_sum = 0.0;
  size_t flat = 0;
  for (size_t c = 0; c < nc; ++c)
  {
    pbvr_mesh one = test_one_cell(&mesh, c);
    pbvr_particles o;
    pbvr_stats s1;
    CHECK_INT(pbvr_sample(&one, &table, &q, &o, &s1), PBVR_OK);
    counts[c] = o.count;
    offsets[c] = off;
    if (off + o.count > out.count ||
      memcmp(o.xyz, out.xyz + 3 * off, sizeof(float) * 3 * o.count) != 0 ||
      memcmp(o.scalar, out.scalar + off, sizeof(float) * o.count) != 0 ||
      memcmp(o.pass, out.pass + off, sizeof(uint16_t) * o.count) != 0 ||
      memcmp(o.normal, out.normal + 3 * off, sizeof(float) * 3 * o.count) != 0)
      ++slice_mismatch;
    off += o.count;
    pbvr_particles_free(&o);

    pbvr_tet tet;
    test_cell_tet(&mesh, c, &table, &tet);
    flat += tet.status == PBVR_TET_FLAT;
    pbvr_exact_piece pieces[128];
    double n = pbvr_exact_count(&table, &tet, pieces);
    double total = n * R;
    CHECK_REL(s1.estimate, total, 1e-15);
    est_sum += total;
    double fl = floor(n), f = n - fl;
    size_t in_pass[16] = { 0 };
    for (size_t j = 0; j < counts[c]; ++j)
      ++in_pass[out.pass[offsets[c] + j] & 15];
    for (int r = 0; r < R; ++r)
    {
      double extra = (double)in_pass[r] - fl;
      CHECK_MSG(extra == 0.0 || extra == 1.0, "cell %zu pass %d: count %zu, n = %.6f", c, r,
        in_pass[r], n);
      ones += extra;
    }
    fsum += R * f;
    fvar += R * f * (1.0 - f);
  }
  offsets[nc] = off;
  CHECK_INT(off, out.count);
  CHECK_INT(slice_mismatch, 0);
  CHECK_INT(flat, 0);
  CHECK_REL(st.estimate, est_sum, 1e-12);
  printf("rounding: %.0f ones, expected %.1f +- %.1f\n", ones, fsum, sqrt(fvar));
  CHECK_MSG(fabs(ones - fsum) <= 4.0 * sqrt(fvar), "Bernoulli total %.0f vs %.2f (4 sigma %.2f)",
    ones, fsum, 4.0 * sqrt(fvar));

  /* Per particle: inside, scalar, normal, and the Rosenblatt transform. */
  size_t N = out.count;
  double* u1 = malloc(sizeof(double) * N);
  double* u2 = malloc(sizeof(double) * N);
  double* u3 = malloc(sizeof(double) * N);
  size_t outside = 0, bad_scalar = 0, bad_normal = 0, pass_counts[16] = { 0 };
  double worst_lambda = 0.0;
  for (size_t c = 0; c < nc; ++c)
  {
    if (counts[c] == 0)
      continue;
    double v[4][3], S[4];
    test_cell_data(&mesh, c, v, S);
    cell_reference ref;
    cell_reference_init(&ref, &table, v, S);
    double gdata = (double)ref.r.gnorm * (table.range_max - table.range_min);
    for (size_t i = offsets[c]; i < offsets[c + 1]; ++i)
    {
      double xp[3] = { out.xyz[3 * i], out.xyz[3 * i + 1], out.xyz[3 * i + 2] };
      double lam[4];
      test_barycentric(v, xp, lam);
      double lmin = fmin(fmin(lam[0], lam[1]), fmin(lam[2], lam[3]));
      if (lmin < worst_lambda)
        worst_lambda = lmin;
      outside += lmin < -1e-6;
      double Si = lam[0] * S[0] + lam[1] * S[1] + lam[2] * S[2] + lam[3] * S[3];
      double xmax = fmax(fabs(xp[0]), fmax(fabs(xp[1]), fabs(xp[2])));
      double tol = 4.0 * FLT_EPSILON * (fabs(Si) + gdata * xmax) + 1e-12;
      if (!(fabs(out.scalar[i] - Si) <= tol))
      {
        if (bad_scalar++ < 5)
          fprintf(stderr, "cell %zu particle %zu: scalar %.9g, interpolated %.9g\n", c, i,
            out.scalar[i], Si);
      }
      for (int k = 0; k < 3; ++k)
        if (!(fabs(out.normal[3 * i + k] + (double)(ref.r.g[k] / ref.r.gnorm)) <= 1e-6))
          ++bad_normal;
      if (out.pass[i] < R)
        pass_counts[out.pass[i]]++;
      double uu[3];
      rosenblatt(&ref, xp, uu);
      u1[i] = uu[0];
      u2[i] = uu[1];
      u3[i] = uu[2];
    }
    cell_reference_free(&ref);
  }
  printf("most negative barycentric coordinate %.3g\n", worst_lambda);
  CHECK_INT(outside, 0);
  CHECK_INT(bad_scalar, 0);
  CHECK_INT(bad_normal, 0);

  const double crit = PBVR_KS_CRIT_0001 / sqrt((double)N);
  double D1 = test_ks(u1, N, NULL), D2 = test_ks(u2, N, NULL), D3 = test_ks(u3, N, NULL);
  printf("KS over %zu particles: D(s) = %.5f, D(area) = %.5f, D(chord) = %.5f, critical %.5f\n",
    N, D1, D2, D3, crit);
  CHECK_MSG(D1 < crit, "scalar PIT: D = %.5f >= %.5f", D1, crit);
  CHECK_MSG(D2 < crit, "cross-section area PIT: D = %.5f >= %.5f", D2, crit);
  CHECK_MSG(D3 < crit, "chord PIT: D = %.5f >= %.5f", D3, crit);

  double chi2 = 0.0, expect = (double)N / R;
  size_t in_range = 0;
  for (int k = 0; k < R; ++k)
  {
    chi2 += (pass_counts[k] - expect) * (pass_counts[k] - expect) / expect;
    in_range += pass_counts[k];
  }
  CHECK_INT(in_range, N);
  printf("passes: chi-square %.2f (15 dof, critical 37.70)\n", chi2);
  CHECK_MSG(chi2 < 37.70, "pass chi-square %.2f", chi2);

  free(u1);
  free(u2);
  free(u3);
  free(counts);
  free(offsets);
  pbvr_particles_free(&out);
  pbvr_density_free(&table);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}

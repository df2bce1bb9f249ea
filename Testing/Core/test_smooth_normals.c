/* Smooth normals from point gradients (pbvr_gradient.h,
 * pbvr_params.point_gradients), on synthetic meshes of cubes split into 6
 * tets over [-1, 1]^3 with double scalars of fields made here:
 *
 * - a linear field s = a·x + b: every point gradient is a, to float32's
 *   rounding of a (the tets' gradients are a to double rounding), and every
 *   particle's smooth normal is -a/|a| to float32 rounding (1e-6), as its
 *   flat one is;
 * - the gradients are byte-identical for 1, 2 and 3 threads, and so are
 *   the smoothly shaded particles (xyz, scalar, pass, normal);
 * - point gradients that are all zero give, byte for byte, the particles
 *   of a run without them (the cell's normal where the sum is zero), and a
 *   run with normals off makes no normals with or without them;
 * - a quadratic field s = |x|^2: each particle's normal is
 *   -normalize(Σ λ_i G_i) at its position (λ computed here in long double,
 *   1e-5); on a shared face both cells' interpolations agree (1e-6); and
 *   over the pairs of particles of different cells closer than h = 0.02
 *   (away from the centre, |x| > 0.4) the smooth normals differ by at most
 *   0.06 while the flat ones jump by more than 0.25 (the smooth largest
 *   difference below a fifth of the flat one).
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_gradient.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"
#include "pbvr_test_mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef double (*field_fn)(const float x[3]);

static double linear_field(const float x[3])
{
  return 0.5 * x[0] - 0.25 * x[1] + 0.75 * x[2] + 0.3;
}

static double quadratic_field(const float x[3])
{
  return (double)x[0] * x[0] + (double)x[1] * x[1] + (double)x[2] * x[2];
}

/* The mesh of syn with f's values at its points (double, owned by *values). */
static pbvr_mesh mesh_with(const pbvr_synthetic* syn, field_fn f, double** values)
{
  *values = malloc(sizeof(double) * syn->npoints);
  for (size_t p = 0; p < syn->npoints; ++p)
    (*values)[p] = f(syn->points + 3 * p);
  pbvr_mesh m = { syn->npoints, syn->ncells, syn->points, PBVR_FLOAT32, *values, PBVR_FLOAT64,
    syn->tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  return m;
}

/* A constant opacity of 0.5 over [lo, hi], u = 1, l = 0.02. */
static void constant_table(pbvr_density_table* t, double lo, double hi)
{
  const double x[] = { lo, hi };
  const double a[] = { 0.5, 0.5 };
  CHECK_INT(pbvr_density_build(t, x, a, 2, lo, hi, 1.0, 0.02, 64), PBVR_OK);
}

static pbvr_params cell_order_params(const float* gradients, int threads)
{
  pbvr_params p;
  pbvr_params_default(&p);
  p.compute_normals = 1;
  p.order = PBVR_ORDER_CELL;
  p.point_gradients = gradients;
  p.threads = threads;
  p.seed = 7;
  return p;
}

static int same_particles(const pbvr_particles* a, const pbvr_particles* b)
{
  const size_t n = a->count;
  return a->count == b->count && memcmp(a->xyz, b->xyz, sizeof(float) * 3 * n) == 0 &&
    memcmp(a->scalar, b->scalar, sizeof(float) * n) == 0 &&
    memcmp(a->pass, b->pass, sizeof(uint16_t) * n) == 0 &&
    (a->normal == NULL) == (b->normal == NULL) &&
    (a->normal == NULL || memcmp(a->normal, b->normal, sizeof(float) * 3 * n) == 0);
}

static void test_linear(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 4, PBVR_FIELD_DISTANCE), 0);
  double* values;
  pbvr_mesh m = mesh_with(&syn, linear_field, &values);
  float* G = malloc(sizeof(float) * 3 * m.npoints);
  CHECK_INT(pbvr_point_gradients(&m, 1, G), PBVR_OK);
  const float a[3] = { 0.5f, -0.25f, 0.75f };
  size_t exact = 0;
  for (size_t p = 0; p < m.npoints; ++p)
  {
    int same = 1;
    for (int c = 0; c < 3; ++c)
    {
      CHECK_NEAR(G[3 * p + c], a[c], 1e-6);
      same &= G[3 * p + c] == a[c];
    }
    exact += (size_t)same;
  }
  printf("linear: %zu of %zu point gradients are a exactly\n", exact, m.npoints);
  CHECK_INT(exact, m.npoints);

  pbvr_density_table t;
  constant_table(&t, -1.2, 1.8);
  pbvr_params p = cell_order_params(G, 1);
  pbvr_particles smooth, flat;
  pbvr_stats st;
  CHECK_INT(pbvr_sample(&m, &t, &p, &smooth, &st), PBVR_OK);
  p.point_gradients = NULL;
  CHECK_INT(pbvr_sample(&m, &t, &p, &flat, &st), PBVR_OK);
  const double len = sqrt(0.5 * 0.5 + 0.25 * 0.25 + 0.75 * 0.75);
  double worst = 0.0;
  for (size_t i = 0; i < smooth.count; ++i)
    for (int c = 0; c < 3; ++c)
    {
      worst = fmax(worst, fabs(smooth.normal[3 * i + c] + a[c] / len));
      worst = fmax(worst, fabs(flat.normal[3 * i + c] + a[c] / len));
    }
  printf("linear: %zu particles, largest normal error %.3g\n", smooth.count, worst);
  CHECK(smooth.count > 1000);
  CHECK(worst <= 1e-6);
  pbvr_particles_free(&smooth);
  pbvr_particles_free(&flat);
  pbvr_density_free(&t);
  free(G);
  free(values);
  pbvr_synthetic_free(&syn);
}

/* Threads, zero gradients, normals off: on the Marschner-Lobb field (float scalars). */
static void test_bytes(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 10, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh m = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars, PBVR_FLOAT32,
    syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  float* G[3];
  for (int k = 0; k < 3; ++k)
  {
    G[k] = malloc(sizeof(float) * 3 * m.npoints);
    CHECK_INT(pbvr_point_gradients(&m, k + 1, G[k]), PBVR_OK);
  }
  CHECK(memcmp(G[0], G[1], sizeof(float) * 3 * m.npoints) == 0);
  CHECK(memcmp(G[0], G[2], sizeof(float) * 3 * m.npoints) == 0);

  pbvr_density_table t;
  constant_table(&t, 0.0, 1.0);
  pbvr_params p = cell_order_params(G[0], 1);
  p.order = PBVR_ORDER_PASS;
  p.repeat_level = 4;
  pbvr_particles one, two, zero, flat, off, off_smooth;
  pbvr_stats st;
  CHECK_INT(pbvr_sample(&m, &t, &p, &one, &st), PBVR_OK);
  p.threads = 2;
  CHECK_INT(pbvr_sample(&m, &t, &p, &two, &st), PBVR_OK);
  CHECK(same_particles(&one, &two));
  memset(G[1], 0, sizeof(float) * 3 * m.npoints);
  p.point_gradients = G[1];
  CHECK_INT(pbvr_sample(&m, &t, &p, &zero, &st), PBVR_OK);
  p.point_gradients = NULL;
  CHECK_INT(pbvr_sample(&m, &t, &p, &flat, &st), PBVR_OK);
  CHECK(same_particles(&zero, &flat));
  CHECK(!same_particles(&one, &flat)); /* the smooth normals are other normals */
  p.compute_normals = 0;
  CHECK_INT(pbvr_sample(&m, &t, &p, &off, &st), PBVR_OK);
  p.point_gradients = G[0];
  CHECK_INT(pbvr_sample(&m, &t, &p, &off_smooth, &st), PBVR_OK);
  CHECK(off.normal == NULL && off_smooth.normal == NULL);
  CHECK(same_particles(&off, &off_smooth));
  printf("threads: %zu particles alike for 1 and 2 threads\n", one.count);
  pbvr_particles* all[] = { &one, &two, &zero, &flat, &off, &off_smooth };
  for (int k = 0; k < 6; ++k)
    pbvr_particles_free(all[k]);
  for (int k = 0; k < 3; ++k)
    free(G[k]);
  pbvr_density_free(&t);
  pbvr_synthetic_free(&syn);
}

static double dist3f(const float* a, const float* b)
{
  const double d[3] = { (double)a[0] - b[0], (double)a[1] - b[1], (double)a[2] - b[2] };
  return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

/* The four vertices' gradients of cell c. */
static void cell_gradients(const pbvr_mesh* m, const float* G, size_t c, double g[4][3])
{
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      g[i][k] = G[3 * (size_t)m->tets[4 * c + (size_t)i] + (size_t)k];
}

/* Each particle's normal is the interpolation at its position (in its cell). */
static void check_interpolation(
  const pbvr_mesh* m, const float* G, const pbvr_particles* s, const size_t* offsets)
{
  double worst = 0.0;
  for (size_t c = 0; c < m->ncells; ++c)
  {
    double v[4][3], S[4], g[4][3];
    test_cell_data(m, c, v, S);
    cell_gradients(m, G, c, g);
    for (size_t i = offsets[c]; i < offsets[c + 1]; ++i)
    {
      const double x[3] = { s->xyz[3 * i], s->xyz[3 * i + 1], s->xyz[3 * i + 2] };
      double lam[4];
      float n[3] = { 0.0f, 0.0f, 0.0f };
      test_barycentric(v, x, lam);
      pbvr_gradient_normal(g, lam, n);
      for (int k = 0; k < 3; ++k)
        worst = fmax(worst, fabs((double)n[k] - s->normal[3 * i + (size_t)k]));
    }
  }
  printf("quadratic: each normal the interpolation at its position to %.3g\n", worst);
  CHECK(worst <= 1e-5);
}

/* At the centroid of each face shared by two cells, both interpolations agree. */
static void check_faces(const pbvr_mesh* m, const float* G)
{
  double worst = 0.0;
  size_t faces = 0;
  for (size_t c = 0; c < m->ncells; ++c)
    for (size_t d = c + 1; d < m->ncells; ++d)
    {
      const int64_t* a = m->tets + 4 * c;
      const int64_t* b = m->tets + 4 * d;
      int shared = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          shared += a[i] == b[j];
      if (shared != 3)
        continue;
      double x[3] = { 0.0, 0.0, 0.0 }, va[4][3], vb[4][3], S[4], lam[4], g[4][3];
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          if (a[i] == b[j])
            for (int k = 0; k < 3; ++k)
              x[k] += ((const float*)m->points)[3 * (size_t)a[i] + (size_t)k] / 3.0;
      float na[3] = { 0, 0, 0 }, nb[3] = { 0, 0, 0 };
      test_cell_data(m, c, va, S);
      test_barycentric(va, x, lam);
      cell_gradients(m, G, c, g);
      CHECK(pbvr_gradient_normal(g, lam, na));
      test_cell_data(m, d, vb, S);
      test_barycentric(vb, x, lam);
      cell_gradients(m, G, d, g);
      CHECK(pbvr_gradient_normal(g, lam, nb));
      for (int k = 0; k < 3; ++k)
        worst = fmax(worst, fabs((double)na[k] - nb[k]));
      ++faces;
    }
  printf("quadratic: %zu shared faces, the two cells' normals at their centroids agree to %.3g\n",
    faces, worst);
  CHECK(faces > 0);
  CHECK(worst <= 1e-6);
}

typedef struct by_x
{
  float x;
  size_t i;
} by_x;

static int compare_x(const void* a, const void* b)
{
  const float u = ((const by_x*)a)->x, v = ((const by_x*)b)->x;
  return (u > v) - (u < v);
}

/* Over pairs of particles of different cells closer than h, both away from
 * the centre: the largest difference of their normals (a sweep along x). */
static double largest_jump(const pbvr_particles* s, const size_t* cell, double h, size_t* pairs)
{
  const float zero[3] = { 0.0f, 0.0f, 0.0f };
  by_x* order = malloc(sizeof(by_x) * (s->count ? s->count : 1));
  size_t n = 0;
  for (size_t i = 0; i < s->count; ++i)
    if (dist3f(s->xyz + 3 * i, zero) > 0.4)
      order[n++] = (by_x){ s->xyz[3 * i], i };
  qsort(order, n, sizeof(by_x), compare_x);
  double worst = 0.0;
  *pairs = 0;
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n && order[b].x - order[a].x < h; ++b)
    {
      const size_t i = order[a].i, j = order[b].i;
      if (cell[i] == cell[j] || dist3f(s->xyz + 3 * i, s->xyz + 3 * j) >= h)
        continue;
      ++*pairs;
      for (int k = 0; k < 3; ++k)
        worst = fmax(worst, fabs((double)s->normal[3 * i + k] - s->normal[3 * j + k]));
    }
  free(order);
  return worst;
}

static void test_quadratic(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 4, PBVR_FIELD_DISTANCE), 0);
  double* values;
  pbvr_mesh m = mesh_with(&syn, quadratic_field, &values);
  float* G = malloc(sizeof(float) * 3 * m.npoints);
  CHECK_INT(pbvr_point_gradients(&m, 0, G), PBVR_OK);
  pbvr_density_table t;
  constant_table(&t, 0.0, 3.0);
  pbvr_params p = cell_order_params(G, 1);
  p.repeat_level = 4; /* in cell order: 4 passes' particles, denser */
  size_t* counts = malloc(sizeof(size_t) * m.ncells);
  size_t* offsets = malloc(sizeof(size_t) * (m.ncells + 1));
  CHECK_INT(test_cell_counts(&m, &t, &p, counts, NULL), PBVR_OK);
  test_offsets(counts, m.ncells, offsets);
  pbvr_particles smooth, flat;
  pbvr_stats st;
  CHECK_INT(pbvr_sample(&m, &t, &p, &smooth, &st), PBVR_OK);
  p.point_gradients = NULL;
  CHECK_INT(pbvr_sample(&m, &t, &p, &flat, &st), PBVR_OK);
  CHECK_INT(smooth.count, offsets[m.ncells]);
  size_t* cell = malloc(sizeof(size_t) * (smooth.count ? smooth.count : 1));
  for (size_t c = 0; c < m.ncells; ++c)
    for (size_t i = offsets[c]; i < offsets[c + 1]; ++i)
      cell[i] = c;
  check_interpolation(&m, G, &smooth, offsets);
  check_faces(&m, G);
  size_t ns, nf;
  const double js = largest_jump(&smooth, cell, 0.02, &ns);
  const double jf = largest_jump(&flat, cell, 0.02, &nf);
  printf("quadratic: %zu particles, %zu pairs across cells closer than 0.02: largest normal "
         "difference smooth %.4f, flat %.4f\n",
    smooth.count, ns, js, jf);
  CHECK(ns > 100);
  CHECK(js <= 0.06);
  CHECK(jf > 0.25);
  CHECK(js < 0.2 * jf);
  free(cell);
  free(counts);
  free(offsets);
  pbvr_particles_free(&smooth);
  pbvr_particles_free(&flat);
  pbvr_density_free(&t);
  free(G);
  free(values);
  pbvr_synthetic_free(&syn);
}

int main(void)
{
  test_linear();
  test_bytes();
  test_quadratic();
  PBVR_TEST_END();
}

/* Degenerate input and the error paths of pbvr_sample, for every method.
 *
 * A mesh of 8 cells (double precision, each with its own points):
 *  0 a good cell, positively oriented;  1 its inverted twin (two vertices
 *  swapped, moved by +3 in x); 2 zero volume (coplanar); 3 flat (four
 *  equal values); 4 NaN scalar; 5 NaN coordinate; 6 infinite coordinate;
 *  7 a second good cell.
 * - no crash; cells_zero_volume = 1, cells_flat = 1, cells_invalid = 3;
 * - zero-volume and invalid cells get 0 particles and estimate 0;
 * - the inverted cell's expected count is its twin's (1e-12 relative; for
 *   Monte Carlo, whose points depend on the vertex order, both within 2%
 *   of the exact count with K = 1e5, about 10 sigma);
 * - the flat cell's expected count is V ρ(s0), and its normals are zero;
 *   the good cells' normals are -g/|g|;
 * - out-of-range point ids: PBVR_ERR_MESH, empty output;
 * - max_particles below the count: PBVR_ERR_TOO_MANY, stats.particles set,
 *   empty output;
 * - a progress callback that returns 1: PBVR_ERR_ABORTED, empty output,
 *   with one thread and with two; one that aborts in the scatter too;
 * - an all-zero TF: 0 particles and no error (and the cell classes still
 *   counted as for any TF);
 * - a cell count beyond 32 bits: PBVR_ERR_TOO_MANY; bad parameters:
 *   PBVR_ERR_ARGUMENT or PBVR_ERR_NO_PREGEN; an empty mesh: no particles.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_exact.h"
#include "pbvr_sampler.h"
#include "pbvr_test.h"
#include "pbvr_test_mesh.h"

#include <math.h>
#include <string.h>

enum { NCELLS = 8 };
static double points[4 * NCELLS][3];
static double scalars[4 * NCELLS];
static int64_t tets[4 * NCELLS];

static void set_cell(int c, const double v[4][3], const double S[4])
{
  for (int i = 0; i < 4; ++i)
  {
    memcpy(points[4 * c + i], v[i], sizeof(double) * 3);
    scalars[4 * c + i] = S[i];
    tets[4 * c + i] = 4 * c + i;
  }
}

static void make_mesh(void)
{
  const double good[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  const double gS[4] = { 0.1, 0.5, 0.7, 0.9 };
  set_cell(0, good, gS);
  /* The twin: vertices 1 and 2 swapped (negative det), moved by +3 in x. */
  const double twin[4][3] = { { 3, 0, 0 }, { 3, 1, 0 }, { 4, 0, 0 }, { 3, 0, 1 } };
  const double tS[4] = { 0.1, 0.7, 0.5, 0.9 };
  set_cell(1, twin, tS);
  const double flat_v[4][3] = { { 0, 2, 0 }, { 1, 2, 0 }, { 0, 3, 0 }, { 1, 3, 0 } };
  set_cell(2, flat_v, gS); /* coplanar: zero volume */
  const double f[4][3] = { { 0, 0, 2 }, { 1, 0, 2 }, { 0, 1, 2 }, { 0, 0, 3 } };
  const double fS[4] = { 0.45, 0.45, 0.45, 0.45 };
  set_cell(3, f, fS);
  const double n4[4][3] = { { 5, 0, 0 }, { 6, 0, 0 }, { 5, 1, 0 }, { 5, 0, 1 } };
  const double nS[4] = { 0.1, NAN, 0.7, 0.9 };
  set_cell(4, n4, nS);
  const double n5[4][3] = { { 7, 0, 0 }, { 8, NAN, 0 }, { 7, 1, 0 }, { 7, 0, 1 } };
  set_cell(5, n5, gS);
  const double n6[4][3] = { { 9, 0, 0 }, { 10, 0, 0 }, { 9, INFINITY, 0 }, { 9, 0, 1 } };
  set_cell(6, n6, gS);
  const double g2[4][3] = { { 0, 5, 5 }, { 0.5, 6, 5 }, { 1, 5, 6.5 }, { -0.5, 5.5, 5.5 } };
  const double g2S[4] = { 0.9, 0.2, 0.35, 0.6 };
  set_cell(7, g2, g2S);
}

static int abort_now(void* user, double fraction)
{
  (void)fraction;
  ++*(int*)user;
  return 1;
}

/* Lets the counting pass finish, then aborts (in the scatter into the output). */
static int abort_in_fill(void* user, double fraction)
{
  ++*(int*)user;
  return fraction > 0.95; /* the scatter into the output, after the counting pass filled */
}

static int count_calls(void* user, double fraction)
{
  (void)fraction;
  ++*(int*)user;
  return 0;
}

static int is_empty(const pbvr_particles* o)
{
  return o->count == 0 && !o->xyz && !o->scalar && !o->pass && !o->normal;
}

int main(void)
{
  make_mesh();
  pbvr_mesh mesh = { 4 * NCELLS, NCELLS, points, PBVR_FLOAT64, scalars, PBVR_FLOAT64, tets,
    NULL, NULL, NULL, PBVR_FLOAT32 };
  const double x[] = { 0.0, 0.3, 0.5, 1.0 };
  const double a[] = { 0.1, 0.6, 0.3, 0.8 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 4, 0.0, 1.0, 1.0, 0.05, 64), PBVR_OK);
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 100000, 11), PBVR_OK);
  const int R = 8;

  /* References per cell. */
  pbvr_tet tets_ref[NCELLS];
  for (int c = 0; c < NCELLS; ++c)
    test_cell_tet(&mesh, (size_t)c, &table, &tets_ref[c]);
  CHECK_INT(tets_ref[0].status, PBVR_TET_OK);
  CHECK_INT(tets_ref[1].status, PBVR_TET_OK);
  CHECK(tets_ref[0].det > 0.0 && tets_ref[1].det < 0.0);
  CHECK_INT(tets_ref[2].status, PBVR_TET_ZERO_VOLUME);
  CHECK_INT(tets_ref[3].status, PBVR_TET_FLAT);
  CHECK_INT(tets_ref[4].status, PBVR_TET_INVALID);
  CHECK_INT(tets_ref[5].status, PBVR_TET_INVALID);
  CHECK_INT(tets_ref[6].status, PBVR_TET_INVALID);
  CHECK_INT(tets_ref[7].status, PBVR_TET_OK);
  pbvr_exact_piece pieces[128];
  const double exact0 = pbvr_exact_count(&table, &tets_ref[0], pieces);
  const double flat_n = tets_ref[3].volume * pbvr_density_eval(&table, 0.45);
  CHECK_REL(flat_n, (1.0 / 6.0) * pbvr_density_eval(&table, 0.45), 1e-15);

  for (int m = 0; m < PBVR_METHOD_COUNT; ++m)
  {
    const char* name = pbvr_method_name((pbvr_method)m);
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = (pbvr_method)m;
    p.pregen = &pre;
    p.repeat_level = R;
    p.seed = 3;
    p.threads = 2;
    p.compute_normals = 1;
    p.samples = m == PBVR_MONTECARLO ? 100000 : 64;
    pbvr_particles out;
    pbvr_stats st;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &out, &st), PBVR_OK);
    CHECK_INT(st.cells_zero_volume, 1);
    CHECK_INT(st.cells_flat, 1);
    CHECK_INT(st.cells_invalid, 3);
    CHECK_INT(st.particles, out.count);
    CHECK(out.count > 0);
    if (m == PBVR_LAYERED || m == PBVR_LAYERED_PAPER)
      CHECK_INT(st.cells_delta, 1); /* the flat cell */
    size_t bad = 0;
    for (size_t i = 0; i < 3 * out.count; ++i)
      bad += !isfinite(out.xyz[i]) || !isfinite(out.normal[i]);
    for (size_t i = 0; i < out.count; ++i)
      bad += !isfinite(out.scalar[i]) || out.pass[i] >= R;
    CHECK_MSG(bad == 0, "%s: %zu non-finite values", name, bad);

    /* Each cell alone. */
    size_t counts[NCELLS], total = 0;
    double est[NCELLS];
    pbvr_particles cell_out[NCELLS];
    for (int c = 0; c < NCELLS; ++c)
    {
      pbvr_mesh one = test_one_cell(&mesh, (size_t)c);
      pbvr_stats s1;
      CHECK_INT(pbvr_sample(&one, &table, &p, &cell_out[c], &s1), PBVR_OK);
      counts[c] = cell_out[c].count;
      est[c] = s1.estimate;
      total += counts[c];
    }
    CHECK_INT(total, out.count);
    for (int c = 2; c <= 6; ++c)
      if (c != 3)
      {
        CHECK_MSG(counts[c] == 0, "%s: degenerate cell %d has %zu particles", name, c, counts[c]);
        CHECK_DBL(est[c], 0.0);
      }
    /* The twins. */
    if (m == PBVR_MONTECARLO)
    {
      CHECK_REL(est[0], exact0 * R, 0.02);
      CHECK_REL(est[1], exact0 * R, 0.02);
    }
    else
      CHECK_REL(est[1], est[0], 1e-12);
    if (m == PBVR_EXACT)
      CHECK_REL(est[0], exact0 * R, 1e-15);
    /* The flat cell: V ρ(s0) per pass, normals zero. */
    CHECK_REL(est[3], flat_n * R, 1e-12);
    CHECK(counts[3] > 0);
    for (size_t i = 0; i < 3 * counts[3]; ++i)
      CHECK_DBL(cell_out[3].normal[i], 0.0);
    for (size_t i = 0; i < counts[3]; ++i)
      CHECK_REL(cell_out[3].scalar[i], 0.45f, 1e-7);
    /* Good cells: the normal is -g/|g|. */
    const int good[3] = { 0, 1, 7 };
    for (int k = 0; k < 3; ++k)
    {
      const pbvr_tet* t = &tets_ref[good[k]];
      for (size_t i = 0; i < counts[good[k]]; ++i)
        for (int j = 0; j < 3; ++j)
          CHECK_NEAR(cell_out[good[k]].normal[3 * i + j], -t->g[j] / t->gnorm, 1e-7);
    }
    printf("%-10s: %zu particles; estimates: good %.2f, twin %.2f, flat %.2f (V rho %.2f)\n",
      name, out.count, est[0], est[1], est[3], flat_n * R);
    for (int c = 0; c < NCELLS; ++c)
      pbvr_particles_free(&cell_out[c]);

    /* Out-of-range point ids. */
    int64_t bad_tets[4 * NCELLS];
    memcpy(bad_tets, tets, sizeof(bad_tets));
    const int64_t wrong[3] = { 4 * NCELLS, -1, INT64_MAX };
    for (int k = 0; k < 3; ++k)
    {
      bad_tets[4 * 5 + 2] = wrong[k];
      pbvr_mesh bm = mesh;
      bm.tets = bad_tets;
      pbvr_particles o;
      pbvr_stats s;
      CHECK_INT(pbvr_sample(&bm, &table, &p, &o, &s), PBVR_ERR_MESH);
      CHECK(is_empty(&o));
      pbvr_particles_free(&o);
      CHECK_INT(pbvr_count(&bm, &table, &p, &s), PBVR_ERR_MESH);
    }

    /* max_particles below the count. */
    {
      pbvr_params q = p;
      q.max_particles = out.count - 1;
      pbvr_particles o;
      pbvr_stats s;
      CHECK_INT(pbvr_sample(&mesh, &table, &q, &o, &s), PBVR_ERR_TOO_MANY);
      CHECK_INT(s.particles, out.count);
      CHECK(is_empty(&o));
      pbvr_particles_free(&o);
      q.max_particles = out.count; /* exactly enough */
      CHECK_INT(pbvr_sample(&mesh, &table, &q, &o, &s), PBVR_OK);
      CHECK_INT(o.count, out.count);
      pbvr_particles_free(&o);
    }

    /* A progress callback that aborts, with one thread and with two. */
    for (int threads = 1; threads <= 2; ++threads)
    {
      pbvr_params q = p;
      int calls = 0;
      q.threads = threads;
      q.progress = abort_now;
      q.progress_user = &calls;
      pbvr_particles o;
      pbvr_stats s;
      int err = pbvr_sample(&mesh, &table, &q, &o, &s);
      CHECK_MSG(err == PBVR_ERR_ABORTED, "%s, %d thread(s): returned %d (%s), callback called %d times",
        name, threads, err, pbvr_strerror(err), calls);
      CHECK(calls >= 1);
      CHECK(is_empty(&o));
      pbvr_particles_free(&o);
    }
    /* Aborted in the scatter, the last tenth. */
    {
      pbvr_params q = p;
      int calls = 0;
      q.threads = 1;
      q.progress = abort_in_fill;
      q.progress_user = &calls;
      pbvr_particles o;
      pbvr_stats s;
      CHECK_INT(pbvr_sample(&mesh, &table, &q, &o, &s), PBVR_ERR_ABORTED);
      CHECK(calls >= 2);
      CHECK(is_empty(&o));
      pbvr_particles_free(&o);
    }
    /* A callback that does not abort changes nothing. */
    {
      pbvr_params q = p;
      int calls = 0;
      q.threads = 1;
      q.progress = count_calls;
      q.progress_user = &calls;
      pbvr_particles o;
      pbvr_stats s;
      CHECK_INT(pbvr_sample(&mesh, &table, &q, &o, &s), PBVR_OK);
      CHECK_INT(o.count, out.count);
      CHECK(calls >= 2);
      CHECK(memcmp(o.xyz, out.xyz, sizeof(float) * 3 * o.count) == 0);
      pbvr_particles_free(&o);
    }
    pbvr_particles_free(&out);
  }

  /* An all-zero TF: no particles, no error, for every method. */
  {
    const double zx[] = { 0.0, 1.0 };
    const double za[] = { 0.0, 0.0 };
    pbvr_density_table zero;
    CHECK_INT(pbvr_density_build(&zero, zx, za, 2, 0.0, 1.0, 1.0, 0.05, 64), PBVR_OK);
    pbvr_pregen zpre;
    CHECK_INT(pbvr_pregen_make(&zpre, &zero, 1000, 1), PBVR_OK);
    CHECK_INT(zpre.N, 0);
    for (int m = 0; m < PBVR_METHOD_COUNT; ++m)
    {
      pbvr_params p;
      pbvr_params_default(&p);
      p.method = (pbvr_method)m;
      p.pregen = &zpre;
      p.threads = 2;
      pbvr_particles o;
      pbvr_stats s;
      CHECK_INT(pbvr_sample(&mesh, &zero, &p, &o, &s), PBVR_OK);
      CHECK_INT(o.count, 0);
      CHECK_INT(s.particles, 0);
      CHECK_DBL(s.estimate, 0.0);
      CHECK_INT(s.cells_zero_volume, 1);
      CHECK_INT(s.cells_invalid, 3);
      CHECK_MSG(s.cells_flat == 1, "%s, zero TF: cells_flat = %zu, the mesh has 1 flat cell",
        pbvr_method_name(p.method), s.cells_flat);
      pbvr_particles_free(&o);
    }
    pbvr_pregen_free(&zpre);
    pbvr_density_free(&zero);
  }

  /* A cell whose count does not fit 32 bits: PBVR_ERR_TOO_MANY, no output. */
  {
    const double hx[] = { 0.0, 1.0 };
    const double ha[] = { 0.9, 0.9 };
    pbvr_density_table huge;
    CHECK_INT(pbvr_density_build(&huge, hx, ha, 2, 0.0, 1.0, 1.0, 1e-4, 4), PBVR_OK);
    pbvr_mesh one = test_one_cell(&mesh, 0); /* V = 1/6, ρ = 2.3e8: n = 3.8e7 */
    pbvr_params p;
    pbvr_params_default(&p);
    p.repeat_level = 144; /* 5.5e9 particles */
    pbvr_particles o;
    pbvr_stats s;
    CHECK_INT(pbvr_sample(&one, &huge, &p, &o, &s), PBVR_ERR_TOO_MANY);
    CHECK(is_empty(&o));
    CHECK_INT(pbvr_count(&one, &huge, &p, &s), PBVR_ERR_TOO_MANY);
    pbvr_density_free(&huge);
  }

  /* Bad parameters. */
  {
    pbvr_params p;
    pbvr_params_default(&p);
    pbvr_particles o;
    pbvr_stats s;
    p.repeat_level = 0;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, &s), PBVR_ERR_ARGUMENT);
    CHECK(is_empty(&o));
    pbvr_params_default(&p);
    p.delta = NAN;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, &s), PBVR_ERR_ARGUMENT);
    pbvr_params_default(&p);
    p.method = PBVR_LAYERED;
    p.pregen = NULL;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, &s), PBVR_ERR_NO_PREGEN);
    CHECK(is_empty(&o));
    p.method = PBVR_LAYERED_PAPER;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, &s), PBVR_ERR_NO_PREGEN);
    CHECK(is_empty(&o));
    pbvr_params_default(&p);
    p.repeat_level = 65536; /* passes are 16-bit */
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, &s), PBVR_ERR_ARGUMENT);
    pbvr_params_default(&p);
    p.method = (pbvr_method)7;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, &s), PBVR_ERR_ARGUMENT);
    pbvr_params_default(&p);
    p.method = PBVR_MONTECARLO;
    p.samples = 0;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, &s), PBVR_ERR_ARGUMENT);
    pbvr_params_default(&p);
    p.threads = -1;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, &s), PBVR_ERR_ARGUMENT);
    CHECK_INT(pbvr_sample(NULL, &table, &p, &o, &s), PBVR_ERR_ARGUMENT);
    CHECK(is_empty(&o));
    for (int m = 0; m < PBVR_METHOD_COUNT; ++m)
    {
      CHECK_INT(pbvr_method_from_name(pbvr_method_name((pbvr_method)m)), m);
      CHECK_INT(pbvr_method_from_label(pbvr_method_label((pbvr_method)m)), m);
    }
    CHECK_INT(pbvr_method_from_name("nonsense"), -1);
    CHECK_INT(pbvr_method_from_label("nonsense"), -1);
    CHECK_INT(pbvr_method_from_name("layered-paper"), PBVR_LAYERED_PAPER);
    CHECK_INT(pbvr_method_from_label("Layered (paper)"), PBVR_LAYERED_PAPER);
    CHECK(strcmp(pbvr_method_name((pbvr_method)PBVR_METHOD_COUNT), "unknown") == 0);
    CHECK(strcmp(pbvr_method_label((pbvr_method)-1), "unknown") == 0);
    CHECK_INT(pbvr_method_offered(PBVR_LAYERED), 1);
    CHECK_INT(pbvr_method_offered(PBVR_MONTECARLO), 0);
    CHECK_INT(pbvr_method_offered((pbvr_method)PBVR_METHOD_COUNT), 0);
    /* An empty mesh: no particles, no error. */
    pbvr_params_default(&p);
    pbvr_mesh none = mesh;
    none.ncells = 0;
    CHECK_INT(pbvr_sample(&none, &table, &p, &o, &s), PBVR_OK);
    CHECK_INT(o.count, 0);
    pbvr_particles_free(&o);
  }

  pbvr_pregen_free(&pre);
  pbvr_density_free(&table);
  PBVR_TEST_END();
}

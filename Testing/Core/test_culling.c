/* Cells outside the transfer function's support are culled (pbvr_sampler.h,
 * pbvr_density_support), on a synthetic Marschner-Lobb mesh of 24,576 cells:
 *
 * - a spike non-zero on (0.49, 0.51): stats.cells_culled equals the number
 *   of cells whose four values all lie at or beyond those points, counted
 *   here from the raw values, and is most of the mesh;
 * - for every method, the particles are byte-identical to those of a mesh
 *   made of the other cells alone (keys from points), so culling drops
 *   nothing and changes nothing;
 * - with the mesh's index (per-point keys, per-cell and per-chunk float
 *   ranges) the particles and statistics are the same, bit for bit; the
 *   index holds the keys and the ranges of the raw values;
 * - a TF non-zero at 0 (support (-inf, 0.3)) culls only cells at or above
 *   0.3; a TF non-zero everywhere culls nothing.
 *
 * Cells outside the view (pbvr_params.view_planes): six planes around the
 * box [0, 1] x [-1, 0] x [0, 1], one eighth of the mesh's [-1, 1]^3:
 * - stats.cells_outside_view equals the cells whose four points all lie
 *   outside one plane, counted here, and leaves at most 20 % of the cells
 *   (one eighth and the cells straddling its faces: (9/16)^3 = 17.8 %);
 * - the particles, for Exact, Layered and Previous, are byte-identical to
 *   those of a mesh made of the other cells alone, and every particle of
 *   the whole mesh inside the box is among them (nothing in view is lost);
 * - with the index (its chunks' boxes skip whole chunks) the particles and
 *   the statistics are the same, bit for bit, with the spike TF too (cells
 *   both outside the support and the view count as culled, as without it);
 * - a plane that every point lies inside changes nothing; a negative
 *   plane count, or planes NULL with a count, is refused.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Cells of the mesh whose values all lie at or below lo or at or above hi. */
static size_t outside(const pbvr_synthetic* syn, double lo, double hi, int64_t* kept, size_t* nkept)
{
  size_t n = 0;
  *nkept = 0;
  for (size_t c = 0; c < syn->ncells; ++c)
  {
    double mn = INFINITY, mx = -INFINITY;
    for (int i = 0; i < 4; ++i)
    {
      double s = syn->scalars[syn->tets[4 * c + (size_t)i]];
      mn = s < mn ? s : mn;
      mx = s > mx ? s : mx;
    }
    if (mx <= lo || mn >= hi)
      ++n;
    else if (kept)
      memcpy(kept + 4 * (*nkept)++, syn->tets + 4 * c, 4 * sizeof(int64_t));
  }
  return n;
}

/* The box [0, 1] x [-1, 0] x [0, 1] as six planes, inside >= 0. */
static const double view_box[24] = { 1, 0, 0, 0, -1, 0, 0, 1, 0, 1, 0, 1, 0, -1, 0, 0, 0, 0, 1, 0,
  0, 0, -1, 1 };

static int in_view(const double* planes, int n, const double x[3])
{
  for (int j = 0; j < n; ++j)
    if (planes[4 * j] * x[0] + planes[4 * j + 1] * x[1] + planes[4 * j + 2] * x[2] + planes[4 * j + 3] < 0.0)
      return 0;
  return 1;
}

/* Particles strictly inside the box (a margin of 1e-6 from its faces). */
static size_t inside_box(const pbvr_particles* p)
{
  size_t n = 0;
  for (size_t i = 0; i < p->count; ++i)
  {
    const float* x = p->xyz + 3 * i;
    n += x[0] > 1e-6f && x[0] < 1 - 1e-6f && x[1] > -1 + 1e-6f && x[1] < -1e-6f && x[2] > 1e-6f &&
      x[2] < 1 - 1e-6f;
  }
  return n;
}

static void test_view(const pbvr_synthetic* syn, const pbvr_mesh* mesh, const pbvr_mesh* indexed,
  int64_t* kept)
{
  /* The cells outside, counted from the points. */
  size_t want = 0, nkept = 0;
  for (size_t c = 0; c < syn->ncells; ++c)
  {
    int out = 0;
    for (int j = 0; j < 6 && !out; ++j)
    {
      out = 1;
      for (int i = 0; i < 4 && out; ++i)
      {
        const float* f = syn->points + 3 * syn->tets[4 * c + (size_t)i];
        const double x[3] = { f[0], f[1], f[2] };
        out = !in_view(view_box + 4 * j, 1, x);
      }
    }
    if (out)
      ++want;
    else
      memcpy(kept + 4 * nkept++, syn->tets + 4 * c, 4 * sizeof(int64_t));
  }
  printf("view of one eighth: %zu of %zu cells outside, %zu kept (%.1f %%)\n", want, syn->ncells, nkept,
    100.0 * (double)nkept / (double)syn->ncells);
  CHECK(nkept >= syn->ncells / 8 && nkept <= syn->ncells / 5);
  pbvr_mesh seen = *mesh;
  seen.ncells = nkept;
  seen.tets = kept;

  const double x[] = { 0.0, 1.0 };
  const double a[] = { 0.1, 0.3 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 2, 0.0, 1.0, 0.05, 0.01, 64), PBVR_OK);
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 20000, 3), PBVR_OK);
  const pbvr_method methods[3] = { PBVR_EXACT, PBVR_LAYERED, PBVR_PREVIOUS };
  for (int k = 0; k < 3; ++k)
  {
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = methods[k];
    p.repeat_level = 4;
    p.pregen = &pre;
    pbvr_particles whole, part, viewed, fast;
    pbvr_stats sw, sp, sv, sf;
    CHECK_INT(pbvr_sample(mesh, &table, &p, &whole, &sw), PBVR_OK);
    CHECK_INT(pbvr_sample(&seen, &table, &p, &part, &sp), PBVR_OK);
    p.view_planes = view_box;
    p.view_plane_count = 6;
    CHECK_INT(pbvr_sample(mesh, &table, &p, &viewed, &sv), PBVR_OK);
    CHECK_INT(pbvr_sample(indexed, &table, &p, &fast, &sf), PBVR_OK);
    printf("%-10s whole mesh %zu particles, in view %zu (%zu inside the box, %zu of the whole mesh's)\n",
      pbvr_method_name(p.method), whole.count, viewed.count, inside_box(&viewed), inside_box(&whole));
    CHECK_INT(sv.cells_outside_view, want);
    CHECK_INT(sw.cells_outside_view, 0);
    CHECK_MSG(viewed.count == part.count && viewed.count > 0 &&
        memcmp(viewed.xyz, part.xyz, sizeof(float) * 3 * part.count) == 0 &&
        memcmp(viewed.scalar, part.scalar, sizeof(float) * part.count) == 0 &&
        memcmp(viewed.pass, part.pass, sizeof(uint16_t) * part.count) == 0,
      "%s: the view's particles are not those of the cells in view", pbvr_method_name(p.method));
    CHECK(inside_box(&viewed) == inside_box(&whole) && inside_box(&whole) > 0);
    CHECK_MSG(fast.count == viewed.count && sf.cells_outside_view == sv.cells_outside_view &&
        sf.cells_culled == sv.cells_culled && sf.estimate == sv.estimate &&
        memcmp(fast.xyz, viewed.xyz, sizeof(float) * 3 * viewed.count) == 0,
      "%s: the index changes the view's particles or statistics", pbvr_method_name(p.method));
    pbvr_particles_free(&whole);
    pbvr_particles_free(&part);
    pbvr_particles_free(&viewed);
    pbvr_particles_free(&fast);
  }
  pbvr_pregen_free(&pre);
  pbvr_density_free(&table);

  /* The spike and the view: culled first, then outside, with or without the index. */
  const double xs[] = { 0.0, 0.49, 0.5, 0.51, 1.0 };
  const double as[] = { 0.0, 0.0, 0.9, 0.0, 0.0 };
  CHECK_INT(pbvr_density_build(&table, xs, as, 5, 0.0, 1.0, 0.05, 0.01, 64), PBVR_OK);
  pbvr_params p;
  pbvr_params_default(&p);
  p.view_planes = view_box;
  p.view_plane_count = 6;
  pbvr_stats s1, s2;
  CHECK_INT(pbvr_count(mesh, &table, &p, &s1), PBVR_OK);
  CHECK_INT(pbvr_count(indexed, &table, &p, &s2), PBVR_OK);
  CHECK(s1.cells_culled > 0 && s1.cells_outside_view > 0);
  CHECK(s1.cells_culled == s2.cells_culled && s1.cells_outside_view == s2.cells_outside_view &&
    s1.particles == s2.particles && s1.estimate == s2.estimate);
  CHECK(s1.cells_culled + s1.cells_outside_view <= syn->ncells);
  /* A plane that holds every point: nothing outside. */
  const double all_in[4] = { 0, 0, 1, 2 };
  p.view_planes = all_in;
  p.view_plane_count = 1;
  pbvr_stats s3;
  p.view_planes = NULL;
  p.view_plane_count = 0;
  CHECK_INT(pbvr_count(mesh, &table, &p, &s2), PBVR_OK);
  p.view_planes = all_in;
  p.view_plane_count = 1;
  CHECK_INT(pbvr_count(indexed, &table, &p, &s3), PBVR_OK);
  CHECK(s3.cells_outside_view == 0 && s3.particles == s2.particles && s3.cells_culled == s2.cells_culled);
  p.view_plane_count = -1;
  CHECK_INT(pbvr_count(mesh, &table, &p, &s3), PBVR_ERR_ARGUMENT);
  p.view_planes = NULL;
  p.view_plane_count = 2;
  CHECK_INT(pbvr_count(mesh, &table, &p, &s3), PBVR_ERR_ARGUMENT);
  pbvr_density_free(&table);
}

int main(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 16, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh mesh = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars, PBVR_FLOAT32,
    syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };

  /* The spike. */
  const double x[] = { 0.0, 0.49, 0.5, 0.51, 1.0 };
  const double a[] = { 0.0, 0.0, 0.9, 0.0, 0.0 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 5, 0.0, 1.0, 0.05, 0.01, 64), PBVR_OK);
  double lo, hi;
  CHECK_INT(pbvr_density_support(&table, &lo, &hi), 1);
  CHECK_DBL(lo, 0.49);
  CHECK_DBL(hi, 0.51);
  int64_t* kept = malloc(sizeof(int64_t) * 4 * syn.ncells);
  size_t nkept;
  size_t want = outside(&syn, 0.49, 0.51, kept, &nkept);
  printf("spike on (0.49, 0.51): %zu of %zu cells outside, %zu touched\n", want, syn.ncells, nkept);
  CHECK(want > syn.ncells / 2 && nkept > 0);
  /* The same mesh with its index (pbvr_mesh.h). */
  pbvr_mesh_index index;
  CHECK_INT(pbvr_mesh_index_build(&index, &mesh, 0), PBVR_OK);
  pbvr_mesh indexed = mesh;
  indexed.index = &index;
  for (size_t c = 0; c < syn.ncells; c += 97)
  {
    double v[4][3], S[4];
    pbvr_mesh_cell(&mesh, c, v, S);
    uint64_t h[4];
    float lo4 = INFINITY, hi4 = -INFINITY;
    for (int i = 0; i < 4; ++i)
    {
      h[i] = index.point_keys[syn.tets[4 * c + (size_t)i]];
      lo4 = (float)S[i] < lo4 ? (float)S[i] : lo4;
      hi4 = (float)S[i] > hi4 ? (float)S[i] : hi4;
    }
    CHECK(pbvr_cell_key(h) == pbvr_cell_key_from_points(v));
    CHECK(index.cell_range[2 * c] == lo4 && index.cell_range[2 * c + 1] == hi4);
    CHECK(index.chunk_range[2 * (c / PBVR_CHUNK)] <= lo4 && index.chunk_range[2 * (c / PBVR_CHUNK) + 1] >= hi4);
  }
  pbvr_mesh touched = mesh;
  touched.ncells = nkept;
  touched.tets = kept;
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 20000, 3), PBVR_OK);
  for (int m = 0; m < PBVR_METHOD_COUNT; ++m)
  {
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = (pbvr_method)m;
    p.repeat_level = 8;
    p.pregen = &pre;
    p.samples = 16;
    pbvr_particles all, part, fast;
    pbvr_stats sa, sp, sf;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &all, &sa), PBVR_OK);
    CHECK_INT(pbvr_sample(&touched, &table, &p, &part, &sp), PBVR_OK);
    CHECK_INT(pbvr_sample(&indexed, &table, &p, &fast, &sf), PBVR_OK);
    CHECK_MSG(fast.count == all.count && sf.cells_culled == sa.cells_culled &&
        sf.cells_flat == sa.cells_flat && sf.estimate == sa.estimate &&
        memcmp(all.xyz, fast.xyz, sizeof(float) * 3 * all.count) == 0 &&
        memcmp(all.pass, fast.pass, sizeof(uint16_t) * all.count) == 0,
      "%s: the index changes the particles or the statistics", pbvr_method_name(p.method));
    pbvr_particles_free(&fast);
    printf("%-10s %zu particles, %zu cells culled (counting %.4f s; touched cells alone %.4f s)\n",
      pbvr_method_name(p.method), all.count, sa.cells_culled, sa.count_seconds, sp.count_seconds);
    CHECK_INT(sa.cells_culled, want);
    CHECK_INT(sp.cells_culled, 0);
    CHECK(all.count > 0);
    CHECK_MSG(all.count == part.count &&
        memcmp(all.xyz, part.xyz, sizeof(float) * 3 * all.count) == 0 &&
        memcmp(all.scalar, part.scalar, sizeof(float) * all.count) == 0 &&
        memcmp(all.pass, part.pass, sizeof(uint16_t) * all.count) == 0,
      "%s: the whole mesh and its touched cells give different particles",
      pbvr_method_name(p.method));
    pbvr_particles_free(&all);
    pbvr_particles_free(&part);
  }
  pbvr_pregen_free(&pre);
  pbvr_density_free(&table);

  /* Non-zero at 0: support (-inf, 0.3). */
  const double x2[] = { 0.0, 0.3, 1.0 };
  const double a2[] = { 0.5, 0.0, 0.0 };
  CHECK_INT(pbvr_density_build(&table, x2, a2, 3, 0.0, 1.0, 0.05, 0.01, 64), PBVR_OK);
  CHECK_INT(pbvr_density_support(&table, &lo, &hi), 1);
  CHECK(lo == -INFINITY);
  CHECK_DBL(hi, 0.3);
  pbvr_params p;
  pbvr_params_default(&p);
  pbvr_stats st;
  CHECK_INT(pbvr_count(&mesh, &table, &p, &st), PBVR_OK);
  CHECK_INT(st.cells_culled, outside(&syn, -INFINITY, 0.3, NULL, &nkept));
  pbvr_stats si;
  CHECK_INT(pbvr_count(&indexed, &table, &p, &si), PBVR_OK);
  CHECK(si.cells_culled == st.cells_culled && si.particles == st.particles);
  /* An index of another mesh is refused. */
  pbvr_mesh wrong = indexed;
  wrong.ncells = syn.ncells - 1;
  CHECK_INT(pbvr_count(&wrong, &table, &p, &si), PBVR_ERR_ARGUMENT);
  pbvr_density_free(&table);

  /* Non-zero everywhere. */
  const double x3[] = { 0.0, 1.0 };
  const double a3[] = { 0.1, 0.3 };
  CHECK_INT(pbvr_density_build(&table, x3, a3, 2, 0.0, 1.0, 0.05, 0.01, 64), PBVR_OK);
  CHECK_INT(pbvr_density_support(&table, &lo, &hi), 1);
  CHECK(lo == -INFINITY && hi == INFINITY);
  CHECK_INT(pbvr_count(&mesh, &table, &p, &st), PBVR_OK);
  CHECK_INT(st.cells_culled, 0);
  pbvr_density_free(&table);

  test_view(&syn, &mesh, &indexed, kept);

  free(kept);
  pbvr_mesh_index_free(&index);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}

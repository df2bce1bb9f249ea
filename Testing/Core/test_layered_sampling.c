/* Layered sampling through the cell loop (pbvr_sample, LAYERED) on a
 * synthetic mesh (Marschner-Lobb, n = 10: 6000 cells):
 *
 * - every pre-generated particle that the insertion test puts inside a
 *   cell maps back (pbvr_layered_to_local, double) into the cell:
 *   barycentric >= -1e-9; the output's float positions are inside to
 *   float rounding (>= -1e-6); the slab holds all of them (a full scan of
 *   the N particles finds the same N_in, on every 60th cell);
 * - a cell's particles come in pass order; within a (cell, pass) they are
 *   distinct, and they are mapped pre-generated particles of that cell
 *   (exactly min(k, N_in) of the k particles of a pass): in the paper's
 *   mode the unshifted ones; in the independent mode the ones of that
 *   pass's shifted box (pbvr_layered_pass_shift), inside the cell in that
 *   box (min(k, N_in') of them, N_in' its own inside count), on every
 *   `every`-th cell;
 * - the per-cell estimate is R times eq. 6's count, or R times the
 *   single-point count for cells thinner than δ; the δ path is taken
 *   (cells_delta > 0 with δ = 0.02) and not taken with δ = 0;
 * - the shortage path (N = 200, R = 144): cells_shortage equals the number
 *   of cells with a pass of more than N_in particles, and those particles
 *   stay inside;
 * - the total estimate with N = 1e5 is within 2% of EXACT's.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_layered.h"
#include "pbvr_previous.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"
#include "pbvr_test_mesh.h"

#include <math.h>
#include <string.h>

typedef struct fpos
{
  float x, y, z;
} fpos;

static int compare_fpos(const void* a, const void* b)
{
  const fpos* p = a;
  const fpos* q = b;
  if (p->x != q->x)
    return p->x < q->x ? -1 : 1;
  if (p->y != q->y)
    return p->y < q->y ? -1 : 1;
  if (p->z != q->z)
    return p->z < q->z ? -1 : 1;
  return 0;
}

static double min4(const double l[4])
{
  return fmin(fmin(l[0], l[1]), fmin(l[2], l[3]));
}

/* A pre-generated particle i of the cell, as the core writes it. */
static fpos mapped(const pbvr_pregen* pre, const pbvr_layered_cell* cell, const pbvr_tet* tet,
  uint32_t i)
{
  double xl[3];
  pbvr_layered_to_local(pre, cell, i, xl);
  fpos f = { (float)(tet->v0[0] + xl[0]), (float)(tet->v0[1] + xl[1]),
    (float)(tet->v0[2] + xl[2]) };
  return f;
}

/* Whether an output position is a pre-generated particle inside the cell:
 * its box coordinate s is found to within the float rounding of the
 * position, and the candidates there are mapped and compared exactly. */
static int from_pregen(const pbvr_pregen* pre, const pbvr_layered_cell* cell,
  const pbvr_tet* tet, const fpos* f)
{
  double xl[3] = { f->x - tet->v0[0], f->y - tet->v0[1], f->z - tet->v0[2] };
  double m = fmax(fabs(f->x), fmax(fabs(f->y), fabs(f->z)));
  double s = cell->a[2] * (cell->L[2][0] * xl[0] + cell->L[2][1] * xl[1] + cell->L[2][2] * xl[2]) +
    cell->b[2];
  double tol = fabs(cell->a[2]) * 4e-7 * (m + 1.0) + 1e-12;
  size_t lo = cell->lo, hi = cell->hi; /* first index with s >= s - tol */
  while (lo < hi)
  {
    size_t mid = lo + (hi - lo) / 2;
    if (pre->s[mid] < s - tol)
      lo = mid + 1;
    else
      hi = mid;
  }
  for (size_t i = lo; i < cell->hi && pre->s[i] <= s + tol; ++i)
  {
    fpos g = mapped(pre, cell, tet, (uint32_t)i);
    if (compare_fpos(&g, f) == 0)
      return pbvr_layered_contains(pre, cell, i);
  }
  return 0;
}

typedef struct summary
{
  size_t particles, outside, not_pass_order, duplicates, wrong_selection, short_cells;
  size_t delta_cells, mapped_outside, mapped_checked, full_scans;
  int partial; /* not every cell's selection checked: the shortage tally is not either */
  double worst_mapped, worst_output;
} summary;

/* Runs LAYERED on the mesh and checks every cell's slice; with map_all,
 * also maps every inside pre-generated particle of every cell back. */
/* The positions the core writes for the particles of the shifted box inside
 * the cell, sorted; returns N_in'. */
static size_t shifted_inside(const pbvr_pregen* pre, const pbvr_layered_cell* cell,
  const pbvr_tet* tet, const pbvr_layered_shift* r, fpos* where)
{
  size_t n = 0;
  for (size_t i = 0; i < pre->N; ++i)
  {
    double q[3], xl[3];
    pbvr_layered_shifted(pre, r, (uint32_t)i, q);
    if (!pbvr_layered_inside(cell, q[0], q[1], q[2]))
      continue;
    pbvr_layered_box_to_local(cell, q, xl);
    fpos f = { (float)(tet->v0[0] + xl[0]), (float)(tet->v0[1] + xl[1]),
      (float)(tet->v0[2] + xl[2]) };
    where[n++] = f;
  }
  qsort(where, n, sizeof(fpos), compare_fpos);
  return n;
}

static summary check_run(const pbvr_mesh* mesh, const pbvr_density_table* table,
  const pbvr_pregen* pre, int R, double delta, int map_all, pbvr_method method, size_t every,
  pbvr_stats* st_out)
{
  summary sm;
  memset(&sm, 0, sizeof(sm));
  pbvr_params p;
  pbvr_params_default(&p);
  p.order = PBVR_ORDER_CELL; /* each cell's particles in one slice */
  p.method = method; /* PBVR_LAYERED or PBVR_LAYERED_PAPER */
  p.pregen = pre;
  p.repeat_level = R;
  p.delta = delta;
  p.seed = 99;
  p.threads = 2;
  pbvr_particles out;
  pbvr_stats st;
  CHECK_INT(pbvr_sample(mesh, table, &p, &out, &st), PBVR_OK);
  *st_out = st;
  sm.particles = out.count;
  size_t nc = mesh->ncells;
  size_t* counts = malloc(sizeof(size_t) * nc);
  double* est = malloc(sizeof(double) * nc);
  size_t* offsets = malloc(sizeof(size_t) * (nc + 1));
  CHECK_INT(test_cell_counts(mesh, table, &p, counts, est), PBVR_OK);
  test_offsets(counts, nc, offsets);
  CHECK_INT(offsets[nc], out.count);
  uint32_t* inside = malloc(sizeof(uint32_t) * (pre->N ? pre->N : 1));
  size_t maxc = 0;
  for (size_t c = 0; c < nc; ++c)
    maxc = counts[c] > maxc ? counts[c] : maxc;
  fpos* cellp = malloc(sizeof(fpos) * (maxc ? maxc : 1));
  fpos* shifted = malloc(sizeof(fpos) * (pre->N ? pre->N : 1));
  const int independent = method == PBVR_LAYERED;
  sm.partial = independent && every > 1;
  for (size_t c = 0; c < nc && offsets[nc] == out.count; ++c)
  {
    double v[4][3], S[4];
    test_cell_data(mesh, c, v, S);
    test_bary bary;
    test_bary_init(&bary, v);
    pbvr_tet tet;
    test_cell_tet(mesh, c, table, &tet);
    CHECK_INT(tet.status, PBVR_TET_OK);
    int thin = !(tet.d[3] >= delta);
    size_t N_in = 0;
    pbvr_layered_cell cell;
    /* Cells whose values all lie outside the TF's support are culled before
     * they are classified: they make nothing and are not counted as thin. */
    double sup_lo, sup_hi;
    int outside = pbvr_density_support(table, &sup_lo, &sup_hi) &&
      (tet.t0 + tet.d[3] <= sup_lo || tet.t0 >= sup_hi);
    /* The expected count of the cell, by the paper's rule. */
    if (thin)
    {
      sm.delta_cells += (size_t)!outside;
      CHECK_DBL(est[c], pbvr_previous_count(table, &tet) * R);
    }
    else
    {
      pbvr_layered_fit(pre, &tet, &cell);
      N_in = pbvr_layered_insert(pre, &cell, map_all ? inside : NULL);
      CHECK_DBL(est[c], pbvr_layered_count(pre, &cell, N_in) * R);
      /* Insertion scans only the slab: on every 60th cell, a scan of all N
       * pre-generated particles, by the core's test and by mapping each
       * back and testing its barycentric coordinates here, finds the same
       * N_in. */
      if (map_all && c % 60 == 0)
      {
        size_t all = 0, mine = 0;
        for (size_t i = 0; i < pre->N; ++i)
        {
          all += (size_t)pbvr_layered_contains(pre, &cell, i);
          double xl[3], xo[3], lam[4];
          pbvr_layered_to_local(pre, &cell, (uint32_t)i, xl);
          for (int k = 0; k < 3; ++k)
            xo[k] = tet.v0[k] + xl[k];
          test_bary_eval(&bary, xo, lam);
          mine += min4(lam) >= 0.0;
        }
        CHECK_MSG(all == N_in && mine == N_in, "cell %zu: N_in %zu from the slab, %zu from a full "
          "scan, %zu by barycentric coordinates", c, N_in, all, mine);
        ++sm.full_scans;
      }
      /* Every inside particle maps back into the cell (double). */
      for (size_t j = 0; map_all && j < N_in; ++j)
      {
        double xl[3], xo[3], lam[4];
        pbvr_layered_to_local(pre, &cell, inside[j], xl);
        for (int k = 0; k < 3; ++k)
          xo[k] = tet.v0[k] + xl[k];
        test_bary_eval(&bary, xo, lam);
        double m = min4(lam);
        if (m < sm.worst_mapped)
          sm.worst_mapped = m;
        sm.mapped_outside += m < -1e-9;
        ++sm.mapped_checked;
      }
    }
    size_t lo = offsets[c], hi = offsets[c + 1];
    int is_short = 0;
    for (size_t i = lo; i < hi;)
    {
      /* One pass: particles i .. e. */
      uint16_t pass = out.pass[i];
      size_t e = i;
      while (e < hi && out.pass[e] == pass)
        ++e;
      if (e < hi && out.pass[e] < pass)
        ++sm.not_pass_order;
      size_t k = e - i, pregen = 0, N_in_pass = N_in;
      const int checked = !thin && (!independent || c % every == 0);
      uint64_t key = pbvr_cell_key_from_points(v);
      if (checked && independent)
      {
        pbvr_layered_shift r = pbvr_layered_pass_shift(p.seed, key, pass);
        N_in_pass = shifted_inside(pre, &cell, &tet, &r, shifted);
      }
      for (size_t j = i; j < e; ++j)
      {
        double xo[3] = { out.xyz[3 * j], out.xyz[3 * j + 1], out.xyz[3 * j + 2] }, lam[4];
        test_bary_eval(&bary, xo, lam);
        double m = min4(lam);
        if (m < sm.worst_output)
          sm.worst_output = m;
        sm.outside += m < -1e-6;
        fpos f = { out.xyz[3 * j], out.xyz[3 * j + 1], out.xyz[3 * j + 2] };
        cellp[j - i] = f;
        if (checked && independent)
          pregen += bsearch(&f, shifted, N_in_pass, sizeof(fpos), compare_fpos) != NULL;
        else if (checked)
          pregen += (size_t)from_pregen(pre, &cell, &tet, &f);
      }
      qsort(cellp, k, sizeof(fpos), compare_fpos);
      for (size_t j = 1; j < k; ++j)
        sm.duplicates += compare_fpos(&cellp[j - 1], &cellp[j]) == 0;
      if (checked)
      {
        size_t want = k < N_in_pass ? k : N_in_pass;
        if (pregen != want)
        {
          if (sm.wrong_selection++ < 5)
            fprintf(stderr, "cell %zu pass %u: %zu of %zu particles are pre-generated, want %zu\n",
              c, pass, pregen, k, want);
        }
        is_short |= k > N_in_pass;
      }
      i = e;
    }
    sm.short_cells += (size_t)is_short;
  }
  free(inside);
  free(shifted);
  free(cellp);
  free(counts);
  free(est);
  free(offsets);
  pbvr_particles_free(&out);
  return sm;
}

static void report(const char* what, const summary* sm, const pbvr_stats* st)
{
  printf("%s: %zu particles, estimate %.1f, delta cells %zu, shortage cells %zu, rejection "
         "fallbacks %zu; most negative barycentric: %zu mapped %.3g, output %.3g\n",
    what, sm->particles, st->estimate, st->cells_delta, st->cells_shortage,
    st->rejection_fallbacks, sm->mapped_checked, sm->worst_mapped, sm->worst_output);
  CHECK(sm->full_scans > 0 || sm->mapped_checked == 0);
  CHECK_INT(sm->outside, 0);
  CHECK_INT(sm->mapped_outside, 0);
  CHECK_INT(sm->not_pass_order, 0);
  CHECK_INT(sm->duplicates, 0);
  CHECK_INT(sm->wrong_selection, 0);
  CHECK_INT(st->particles, sm->particles);
  CHECK_INT(st->cells_delta, sm->delta_cells);
  if (!sm->partial)
    CHECK_INT(st->cells_shortage, sm->short_cells);
}

int main(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 10, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh mesh = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars,
    PBVR_FLOAT32, syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  const double x[] = { 0.0, 0.27, 0.3, 0.33, 0.6, 1.0 };
  const double a[] = { 0.0, 0.0, 0.8, 0.0, 0.0, 0.3 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 6, 0.0, 1.0, 1.0, 0.01, 64), PBVR_OK);

  /* N = 1e5, R = 4, the default δ. */
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 100000, 5), PBVR_OK);
  pbvr_stats st;
  summary sm = check_run(&mesh, &table, &pre, 4, 1.0 / 1024.0, 1, PBVR_LAYERED_PAPER, 1, &st);
  report("paper, N = 1e5, R = 4", &sm, &st);
  pbvr_stats sti;
  summary si = check_run(&mesh, &table, &pre, 4, 1.0 / 1024.0, 0, PBVR_LAYERED, 25, &sti);
  report("independent, N = 1e5, R = 4 (every 25th cell)", &si, &sti);
  /* The two modes count alike: the same N_in, so the same estimate; the
   * paper's rounds R n once per cell, the independent mode n once per
   * (cell, pass): their totals agree within the rounding's spread (at most
   * R / 4 a cell: 4 sigma below 2 sqrt(cells R / 4)). */
  CHECK_DBL(sti.estimate, st.estimate);
  CHECK_MSG(fabs((double)sti.particles - (double)st.particles) <=
      4.0 * sqrt((double)mesh.ncells * 4.0 / 4.0),
    "totals %zu vs %zu", sti.particles, st.particles);
  /* Dense passes (particles 5 times smaller: about 25 times as many, most
   * passes of a cell above 32), whose picks go through the set of the chosen. */
  pbvr_density_table dense;
  CHECK_INT(pbvr_density_build(&dense, x, a, 6, 0.0, 1.0, 1.0, 0.002, 64), PBVR_OK);
  pbvr_pregen dense_pre;
  CHECK_INT(pbvr_pregen_make(&dense_pre, &dense, 100000, 5), PBVR_OK);
  summary sdn =
    check_run(&mesh, &dense, &dense_pre, 2, 1.0 / 1024.0, 0, PBVR_LAYERED, 25, &sti);
  report("independent, dense, N = 1e5, R = 2 (every 25th cell)", &sdn, &sti);
  CHECK(sdn.particles > 20 * sm.particles / 2); /* sm: R = 4 at 25 times fewer per pass */
  pbvr_pregen_free(&dense_pre);
  pbvr_density_free(&dense);
  CHECK(sm.particles > 10000);

  /* Against EXACT's total. */
  pbvr_params p;
  pbvr_params_default(&p);
  p.order = PBVR_ORDER_CELL; /* each cell's particles in one slice */
  p.method = PBVR_EXACT;
  p.repeat_level = 4;
  p.threads = 2;
  pbvr_stats ex;
  CHECK_INT(pbvr_count(&mesh, &table, &p, &ex), PBVR_OK);
  printf("layered estimate %.1f, exact %.1f: %+.3f%%\n", st.estimate, ex.estimate,
    100.0 * (st.estimate - ex.estimate) / ex.estimate);
  CHECK_REL(st.estimate, ex.estimate, 0.02);

  pbvr_pregen_free(&pre);

  /* δ = 0.02: thin cells take single-point integration (N = 2e4 here). */
  CHECK_INT(pbvr_pregen_make(&pre, &table, 20000, 7), PBVR_OK);
  summary sd = check_run(&mesh, &table, &pre, 4, 0.02, 0, PBVR_LAYERED_PAPER, 1, &st);
  report("delta = 0.02", &sd, &st);
  CHECK(st.cells_delta > 0);
  CHECK(st.cells_delta < mesh.ncells / 2);
  /* δ = 0: none (there are no flat cells). */
  summary s0 = check_run(&mesh, &table, &pre, 4, 0.0, 0, PBVR_LAYERED_PAPER, 1, &st);
  report("delta = 0", &s0, &st);
  CHECK_INT(st.cells_delta, 0);
  CHECK_INT(st.cells_flat, 0);
  pbvr_pregen_free(&pre);

  /* The shortage: 200 pre-generated particles, R = 144 (and particles 3
   * times larger, to keep the count moderate). */
  pbvr_density_table big;
  CHECK_INT(pbvr_density_build(&big, x, a, 6, 0.0, 1.0, 1.0, 0.03, 64), PBVR_OK);
  CHECK_INT(pbvr_pregen_make(&pre, &big, 200, 6), PBVR_OK);
  summary ss = check_run(&mesh, &big, &pre, 144, 1.0 / 1024.0, 1, PBVR_LAYERED_PAPER, 1, &st);
  report("paper, N = 200, R = 144", &ss, &st);
  CHECK(st.cells_shortage > 0);
  summary sj = check_run(&mesh, &big, &pre, 144, 1.0 / 1024.0, 0, PBVR_LAYERED, 1, &sti);
  report("independent, N = 200, R = 144", &sj, &sti);
  CHECK(sti.cells_shortage > 0);
  pbvr_pregen_free(&pre);
  pbvr_density_free(&big);

  pbvr_density_free(&table);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}

/* LAYERED's independent passes (pbvr_layered.h): each (cell, pass) picks
 * from its own Cranley-Patterson rotation of the pre-generated box, t1 + r1
 * and t2 + r2 mod 1, and s through the box's CDF F: s' = F^-1(F(s) / M + r3
 * mod 1). The shifted set is again uniform in t1, t2 and ρ-distributed in s;
 * the pass chooses its N_tet among the shifted particles inside Tet'', by
 * rejection from the shifted slab or from the full list, without
 * replacement. F^-1 is here, where the shifted particles need it.
 */
#include "pbvr_layered.h"

#include <math.h>
#include <string.h>

/* The interval of the box whose mass holds u M: cum_box[k] <= u M. */
static int inverse_interval(const pbvr_pregen* pre, double u)
{
  double T = u * pre->M;
  double jf = u * pre->ninv;
  int k = pre->inv_first[jf <= 0.0 ? 0 : (jf >= pre->ninv ? pre->ninv : (int)jf)];
  while (k + 2 < pre->n && pre->cum_box[k + 1] <= T)
    ++k;
  return k;
}

/* F^-1 within interval k: r0 x + (r1 - r0) x^2 / (2 w) = u M - cum_box[k],
 * the root in [0, w], in the form without cancellation. */
static double inverse_in(const pbvr_pregen* pre, int k, double u)
{
  double s0 = pre->s_box[k], w = pre->s_box[k + 1] - s0;
  double r0 = pre->rho_box[k], r1 = pre->rho_box[k + 1];
  double d = u * pre->M - pre->cum_box[k];
  double a = 0.5 * (r1 - r0) / w;
  double disc = r0 * r0 + 4.0 * a * d;
  double den = r0 + sqrt(disc > 0.0 ? disc : 0.0);
  double x = den > 0.0 ? 2.0 * d / den : 0.0;
  x = x > 0.0 ? x : 0.0;
  return s0 + (x < w ? x : w);
}

double pbvr_pregen_inverse(const pbvr_pregen* pre, double u)
{
  return inverse_in(pre, inverse_interval(pre, u), u);
}


static double wrap(double v)
{
  return v >= 1.0 ? v - 1.0 : v;
}

pbvr_layered_shift pbvr_layered_pass_shift(uint64_t seed, uint64_t key, int pass)
{
  pbvr_rng rng = pbvr_rng_make(seed, key, PBVR_STREAM_SHIFT + 4 * (uint64_t)pass);
  pbvr_layered_shift r;
  r.t1 = pbvr_rng_uniform(&rng);
  r.t2 = pbvr_rng_uniform(&rng);
  r.u = pbvr_rng_uniform(&rng);
  return r;
}

void pbvr_layered_shifted(
  const pbvr_pregen* pre, const pbvr_layered_shift* r, uint32_t i, double q[3])
{
  const double* p = pre->ttu + 3 * (size_t)i;
  q[0] = wrap(p[0] + r->t1);
  q[1] = wrap(p[1] + r->t2);
  q[2] = pbvr_pregen_inverse(pre, wrap(p[2] + r->u)); /* as shifted_inside solves it */
}

/* The first particle with u >= x, and the first with u > x. */
static size_t u_bound(const pbvr_pregen* pre, double x)
{
  double jf = x * (double)pre->nu;
  size_t i = pre->u_first[jf <= 0.0 ? 0 : (jf >= (double)pre->nu ? pre->nu : (size_t)jf)];
  while (i < pre->N && pre->ttu[3 * i + 2] < x)
    ++i;
  return i;
}

static size_t u_after(const pbvr_pregen* pre, double x)
{
  size_t i = u_bound(pre, x);
  while (i < pre->N && pre->ttu[3 * i + 2] <= x)
    ++i;
  return i;
}

/* The shifted set's slab: the unshifted indices whose shifted u lies in the
 * slab's [F(S_min), F(S_max)] / M (a hair wider: a particle just outside
 * fails the insertion test anyway), one run or two where it wraps. */
typedef struct runs
{
  size_t b[2], e[2], W;
} runs;

static runs shifted_slab(const pbvr_pregen* pre, const pbvr_layered_cell* cell, double r)
{
  double U0 = cell->U0 - 1e-12, U1 = cell->U1 + 1e-12;
  double A = U0 - r, B = U1 - r;
  runs R = { { 0, 0 }, { 0, 0 }, 0 };
  if (B - A >= 1.0)
  {
    R.e[0] = pre->N;
  }
  else if (A >= 0.0)
  {
    R.b[0] = u_bound(pre, A);
    R.e[0] = u_after(pre, B);
  }
  else if (B < 0.0)
  {
    R.b[0] = u_bound(pre, A + 1.0);
    R.e[0] = u_after(pre, B + 1.0);
  }
  else
  {
    R.b[0] = u_bound(pre, A + 1.0);
    R.e[0] = pre->N;
    R.b[1] = 0;
    R.e[1] = u_after(pre, B);
  }
  for (int k = 0; k < 2; ++k)
    R.e[k] = R.e[k] > R.b[k] ? R.e[k] : R.b[k];
  R.W = (R.e[0] - R.b[0]) + (R.e[1] - R.b[1]);
  return R;
}

static uint32_t run_index(const runs* R, size_t j)
{
  size_t first = R->e[0] - R->b[0];
  return (uint32_t)(j < first ? R->b[0] + j : R->b[1] + (j - first));
}

/* The prefilter of shifted_inside: each coordinate b_c = w_c (t1, t2) +
 * K_c2 s, with the rounding margin of the box's largest magnitudes. */
typedef struct prefilter
{
  double w[4][3]; /* K_c0, K_c1, k0_c; the fourth is the sum */
  double ks[4];   /* K_c2 */
  double m[4];
} prefilter;

static void prefilter_make(prefilter* f, const pbvr_pregen* pre, const pbvr_layered_cell* cell)
{
  const double S = fmax(fabs(pre->s_box[0]), fabs(pre->s_box[pre->n - 1]));
  for (int j = 0; j < 3; ++j)
    f->w[3][j] = 0.0;
  f->ks[3] = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    f->w[c][0] = cell->K[c][0];
    f->w[c][1] = cell->K[c][1];
    f->w[c][2] = cell->k0[c];
    f->ks[c] = cell->K[c][2];
    f->m[c] = 1e-9 * (fabs(f->w[c][0]) + fabs(f->w[c][1]) + fabs(f->ks[c]) * S + fabs(f->w[c][2]) + 1.0);
    for (int j = 0; j < 3; ++j)
      f->w[3][j] += f->w[c][j];
    f->ks[3] += f->ks[c];
  }
  f->m[3] = f->m[0] + f->m[1] + f->m[2];
}

/* Whether shifted particle i is inside Tet''. Before its s is solved for,
 * the interval of the box that holds it bounds s, and a coordinate that is
 * negative over that whole interval (by more than a rounding margin) rules
 * the particle out: most candidates outside go without the square root. */
static int shifted_inside(const pbvr_pregen* pre, const pbvr_layered_cell* cell,
  const prefilter* f, const pbvr_layered_shift* r, uint32_t i)
{
  const double* p = pre->ttu + 3 * (size_t)i;
  const double t1 = wrap(p[0] + r->t1), t2 = wrap(p[1] + r->t2), u = wrap(p[2] + r->u);
  const int k = inverse_interval(pre, u);
  const double s_lo = pre->s_box[k], s_hi = pre->s_box[k + 1];
  int out = 0;
  for (int c = 0; c < 3; ++c)
  {
    double v = f->w[c][0] * t1 + f->w[c][1] * t2 + f->w[c][2];
    out |= v + (f->ks[c] > 0.0 ? f->ks[c] * s_hi : f->ks[c] * s_lo) < -f->m[c];
  }
  /* the fourth: b0 + b1 + b2 <= 1 */
  double v3 = f->w[3][0] * t1 + f->w[3][1] * t2 + f->w[3][2];
  out |= v3 + (f->ks[3] > 0.0 ? f->ks[3] * s_lo : f->ks[3] * s_hi) > 1.0 + f->m[3];
  if (out)
    return 0;
  return pbvr_layered_inside(cell, t1, t2, inverse_in(pre, k, u));
}

/* Inserts i into the open-addressed set (capacity mask + 1, empty slots
 * UINT32_MAX); returns 0 when it was there already. */
static int set_insert(uint32_t* set, uint32_t mask, uint32_t i)
{
  uint32_t h = (uint32_t)((i * 0x9E3779B1u) & mask);
  while (set[h] != UINT32_MAX)
  {
    if (set[h] == i)
      return 0;
    h = (h + 1) & mask;
  }
  set[h] = i;
  return 1;
}

#define PBVR_SHIFT_LINEAR 32
size_t pbvr_layered_choose_shifted(const pbvr_pregen* pre, const pbvr_layered_cell* cell,
  const pbvr_layered_shift* r, size_t take, size_t N_in, pbvr_rng* rng, uint32_t* chosen,
  uint32_t* table)
{
  if (take == 0)
    return 0;
  runs R = shifted_slab(pre, cell, r->u);
  if (R.W == 0)
    return 0;
  prefilter f;
  prefilter_make(&f, pre, cell);
  /* Uniform candidates from the shifted slab, kept if inside and new (a
   * uniform subset), at about take W / N_in tests; given up for the full
   * list after eight times that (N_in' may be short of take). */
  size_t cap = 1; /* the set of the chosen: a power of two, at least 2 take */
  while (cap < 2 * take)
    cap *= 2;
  if (take <= N_in && (take <= PBVR_SHIFT_LINEAR || cap <= pre->N))
  {
    uint32_t mask = 0;
    if (take > PBVR_SHIFT_LINEAR)
    {
      mask = (uint32_t)(cap - 1);
      memset(table, 0xff, sizeof(uint32_t) * cap);
    }
    double expected = (double)take * (double)R.W / (double)N_in;
    size_t budget = 64 + (size_t)(8.0 * expected);
    size_t found = 0;
    for (size_t tries = 0; tries < budget && found < take; ++tries)
    {
      uint32_t i = run_index(&R, pbvr_rng_below(rng, (uint32_t)R.W));
      if (!shifted_inside(pre, cell, &f, r, i))
        continue;
      int fresh = 1;
      if (take > PBVR_SHIFT_LINEAR)
        fresh = set_insert(table, mask, i);
      else
        for (size_t q = 0; q < found && fresh; ++q)
          fresh = chosen[q] != i;
      if (fresh)
        chosen[found++] = i;
    }
    if (found == take)
      return take;
  }
  /* The list of the shifted set's particles inside, and a partial
   * Fisher-Yates shuffle of it. */
  size_t n = 0;
  for (int k = 0; k < 2; ++k)
    for (size_t i = R.b[k]; i < R.e[k]; ++i)
      if (shifted_inside(pre, cell, &f, r, (uint32_t)i))
        chosen[n++] = (uint32_t)i;
  size_t m = take < n ? take : n;
  pbvr_rng_choose(rng, chosen, n, m);
  return m;
}

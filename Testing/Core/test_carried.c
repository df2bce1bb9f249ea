/* A second point array carried by the particles (pbvr_mesh.carried): the
 * density follows the sampled scalars, each particle carries the other
 * array interpolated at its position. On a synthetic mesh (Marschner-Lobb,
 * n = 6: 1,296 tets), for every method, with smooth normals:
 *
 * - carried = the points' x coordinate (a linear field, which barycentric
 *   interpolation reproduces exactly): the run makes the particles of the
 *   run without it, byte for byte in their positions, passes and normals
 *   (the density does not follow the carried array), and each particle's
 *   value is its own float32 x to 2e-6 (measured: exactly), not its
 *   sampled value;
 * - carried = the sampled scalars themselves: each particle's value is the
 *   one the run without it writes, to float32 rounding (1e-6);
 * - the carried run is byte-identical for 1 and 3 threads.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_gradient.h"
#include "pbvr_layered.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int same_bytes(const void* a, const void* b, size_t n)
{
  return (a == NULL) == (b == NULL) && (a == NULL || memcmp(a, b, n) == 0);
}

static void run(const pbvr_mesh* m, const pbvr_density_table* t, pbvr_params p, int threads,
  pbvr_particles* out)
{
  pbvr_stats st;
  p.threads = threads;
  CHECK_INT(pbvr_sample(m, t, &p, out, &st), PBVR_OK);
}

static void test_method(pbvr_method method, const pbvr_mesh* plain, const pbvr_density_table* t,
  const pbvr_pregen* pre, const float* G, const double* x)
{
  pbvr_params p;
  pbvr_params_default(&p);
  p.method = method;
  p.repeat_level = 3;
  p.seed = 11;
  p.pregen = pre;
  p.compute_normals = 1;
  p.point_gradients = G;
  pbvr_particles none, by_x, by_x3, by_s;
  run(plain, t, p, 1, &none);
  pbvr_mesh m = *plain;
  m.carried = x;
  m.carried_type = PBVR_FLOAT64;
  run(&m, t, p, 1, &by_x);
  run(&m, t, p, 3, &by_x3);
  m.carried = plain->scalars;
  m.carried_type = plain->scalars_type;
  run(&m, t, p, 1, &by_s);
  const size_t n = none.count;
  CHECK(n > 1000);
  CHECK_INT(by_x.count, n);
  CHECK_INT(by_s.count, n);
  const int same = by_x.count == n && same_bytes(none.xyz, by_x.xyz, sizeof(float) * 3 * n) &&
    same_bytes(none.pass, by_x.pass, sizeof(uint16_t) * n) &&
    same_bytes(none.normal, by_x.normal, sizeof(float) * 3 * n) &&
    same_bytes(none.pass_offsets, by_x.pass_offsets, sizeof(size_t) * 4);
  CHECK_MSG(same, "%s: the carried run's positions, passes or normals differ", pbvr_method_name(method));
  double worst_x = 0.0, worst_s = 0.0, apart = 0.0; /* apart: carried x from the sampled value */
  for (size_t i = 0; i < n && same && by_s.count == n; ++i)
  {
    worst_x = fmax(worst_x, fabs((double)by_x.scalar[i] - (double)by_x.xyz[3 * i]));
    worst_s = fmax(worst_s, fabs((double)by_s.scalar[i] - (double)none.scalar[i]));
    apart = fmax(apart, fabs((double)by_x.scalar[i] - (double)none.scalar[i]));
  }
  printf("%s: %zu particles; carried x off its own x by at most %.3g (off the sampled value by "
         "up to %.3g), carried scalar off the sampled value by at most %.3g\n",
    pbvr_method_name(method), n, worst_x, apart, worst_s);
  CHECK(worst_x <= 2e-6);
  CHECK(apart > 0.5); /* the values carried are x, not the sampled ones */
  CHECK(worst_s <= 1e-6);
  CHECK_MSG(by_x3.count == n && same_bytes(by_x.xyz, by_x3.xyz, sizeof(float) * 3 * n) &&
      same_bytes(by_x.scalar, by_x3.scalar, sizeof(float) * n),
    "%s: 1 and 3 threads differ", pbvr_method_name(method));
  pbvr_particles_free(&none);
  pbvr_particles_free(&by_x);
  pbvr_particles_free(&by_x3);
  pbvr_particles_free(&by_s);
}

int main(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 6, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh plain = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars, PBVR_FLOAT32,
    syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  double* x = malloc(sizeof(double) * syn.npoints);
  for (size_t i = 0; i < syn.npoints; ++i)
    x[i] = syn.points[3 * i];
  float* G = malloc(sizeof(float) * 3 * syn.npoints);
  CHECK_INT(pbvr_point_gradients(&plain, 1, G), PBVR_OK);
  const double s[] = { 0.0, 0.3, 0.7, 1.0 };
  const double a[] = { 0.0, 0.4, 0.2, 0.6 };
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, s, a, 4, 0.0, 1.0, 1.0, 0.04, 64), PBVR_OK);
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &t, 20000, 5), PBVR_OK);
  for (int method = 0; method < PBVR_METHOD_COUNT; ++method)
    test_method((pbvr_method)method, &plain, &t, &pre, G, x);
  pbvr_pregen_free(&pre);
  pbvr_density_free(&t);
  free(G);
  free(x);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}

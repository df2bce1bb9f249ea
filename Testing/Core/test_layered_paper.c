/* The paper's layered sampling (PBVR_LAYERED_PAPER) reproduces, bit for bit,
 * the particles and statistics the core made before the independent passes,
 * the covering box and the count index were added: FNV-1a hashes of the
 * output arrays, recorded from that version (gcc 12, x86-64, Debian 12),
 * for cases that take every branch of its selection: picks by rejection,
 * the inside list, shortages, δ cells, and R from 1 to 144. */
#include "pbvr_error.h"
#include "pbvr_test.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"

#include <string.h>

static uint64_t fnv(uint64_t h, const void* data, size_t bytes)
{
  const unsigned char* b = data;
  for (size_t i = 0; i < bytes; ++i)
    h = (h ^ b[i]) * 0x100000001b3ull;
  return h;
}

typedef struct paper_case
{
  const char* name;
  pbvr_field field;
  int cubes;
  double side; /* l */
  size_t N;
  int R;
  double delta;
  double margin; /* the TF's range inside the data's by this fraction at each end */
  uint64_t hash; /* of xyz, scalar, pass, normal, pass_offsets and the stats */
} paper_case;

int main(void)
{
  const double x[] = { 0.0, 0.27, 0.3, 0.33, 0.6, 1.0 };
  const double a[] = { 0.0, 0.0, 0.8, 0.0, 0.0, 0.3 };
  const paper_case cases[] = {
    { "ml-10 N=1e5 R=4", PBVR_FIELD_MARSCHNER_LOBB, 10, 0.01, 100000, 4, 1.0 / 1024.0, 0.0, 0x2a2dd03811695d9bull },
    { "ml-10 N=2e4 R=144 delta=0.02", PBVR_FIELD_MARSCHNER_LOBB, 10, 0.01, 20000, 144, 0.02, 0.0, 0xb697303c3974fc52ull },
    { "ml-10 N=200 R=144 (shortage)", PBVR_FIELD_MARSCHNER_LOBB, 10, 0.03, 200, 144, 1.0 / 1024.0, 0.0, 0x3c7581925a759eb7ull },
    { "distance-12 N=5e4 R=1", PBVR_FIELD_DISTANCE, 12, 0.004, 50000, 1, 1.0 / 1024.0, 0.0, 0xdcc0143258b59eccull },
    { "distance-12 narrow TF range", PBVR_FIELD_DISTANCE, 12, 0.004, 50000, 4, 1.0 / 1024.0, 0.3, 0x13f50e0120443653ull },
    { "distance-8 N=3e3 R=16", PBVR_FIELD_DISTANCE, 8, 0.002, 3000, 16, 0.0, 0.0, 0xfd6b61aa674a888bull },
  };
  for (size_t k = 0; k < sizeof(cases) / sizeof(cases[0]); ++k)
  {
    const paper_case* c = &cases[k];
    pbvr_synthetic syn;
    CHECK_INT(pbvr_synthetic_make(&syn, c->cubes, c->field), 0);
    pbvr_mesh mesh = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars,
      PBVR_FLOAT32, syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
    float lo = syn.scalars[0], hi = syn.scalars[0];
    for (size_t i = 0; i < syn.npoints; ++i)
    {
      lo = syn.scalars[i] < lo ? syn.scalars[i] : lo;
      hi = syn.scalars[i] > hi ? syn.scalars[i] : hi;
    }
    /* The TF over the data's range, or inside it by the margin. */
    double r0 = lo + c->margin * (hi - lo), r1 = hi - c->margin * (hi - lo), xs[6];
    for (int i = 0; i < 6; ++i)
      xs[i] = r0 + x[i] * (r1 - r0);
    pbvr_density_table table;
    CHECK_INT(pbvr_density_build(&table, xs, a, 6, r0, r1, 1.0, c->side, 64), PBVR_OK);
    pbvr_pregen pre;
    CHECK_INT(pbvr_pregen_make(&pre, &table, c->N, 17 + k), PBVR_OK);
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = PBVR_LAYERED_PAPER;
    p.pregen = &pre;
    p.repeat_level = c->R;
    p.delta = c->delta;
    p.seed = 1234 + k;
    p.threads = 2;
    p.compute_normals = 1;
    pbvr_particles out;
    pbvr_stats st;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &out, &st), PBVR_OK);
    uint64_t h = 0xcbf29ce484222325ull;
    h = fnv(h, out.xyz, sizeof(float) * 3 * out.count);
    h = fnv(h, out.scalar, sizeof(float) * out.count);
    h = fnv(h, out.pass, sizeof(uint16_t) * out.count);
    h = fnv(h, out.normal, sizeof(float) * 3 * out.count);
    h = fnv(h, out.pass_offsets, sizeof(size_t) * (size_t)(c->R + 1));
    const size_t tallies[] = { st.particles, st.cells_culled, st.cells_flat, st.cells_delta,
      st.cells_shortage, st.rejection_fallbacks };
    h = fnv(h, tallies, sizeof(tallies));
    h = fnv(h, &st.estimate, sizeof(double));
    printf("%-32s %9zu particles, %5zu delta, %5zu short, hash 0x%016" PRIx64 "\n", c->name,
      out.count, st.cells_delta, st.cells_shortage, h);
    CHECK_MSG(h == c->hash, "%s: hash 0x%016" PRIx64 ", recorded 0x%016" PRIx64, c->name, h,
      c->hash);
    pbvr_particles_free(&out);
    pbvr_pregen_free(&pre);
    pbvr_density_free(&table);
    pbvr_synthetic_free(&syn);
  }
  PBVR_TEST_END();
}

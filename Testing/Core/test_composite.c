/* Per-pass depth compositing (pbvr_composite.h) of pass images
 * (pbvr_splat_hits): the particles of every pass split among 1 to 5 "ranks"
 * in rank order, each rank's passes drawn alone, sorted into bands,
 * composited band by band and summed, give pbvr_splat's frame of all of
 * them bit for bit.
 *
 * The particles (30,000 over 12 passes in two blocks a rank, 96 x 80
 * pixels, sides of 0.7 to 3.5 pixels, LUT colours and shading through a
 * perspective-like view) are made to collide: a quarter of them repeat an
 * earlier particle's window position and depth with another colour, in
 * another rank when there are several, so the ties between ranks are
 * many and the lower rank must win them; a scene depth occludes some.
 * Checked for 1, 2, 3 and 5 ranks, 1 and 2 threads, batches of 1, 5 and
 * 12 passes, with and without the scene depth; and the bands' edges
 * (pbvr_band_start against floor(q bands / pixels), every pixel in
 * exactly one band), the stable sort by band, and a batch drawing only
 * passes first .. first + count - 1 (the rest of the hits' passes).
 */
#include "pbvr_composite.h"
#include "pbvr_test.h"

#include <string.h>

enum
{
  W = 96,
  H = 80,
  PASSES = 12,
  PER_PASS = 2500
};

typedef struct particles
{
  float xyz[3 * PASSES * PER_PASS];
  float scalar[PASSES * PER_PASS];
  float normal[3 * PASSES * PER_PASS];
} particles;

static void make(particles* p, test_rng* rng)
{
  for (int i = 0; i < PASSES * PER_PASS; i++)
  {
    const int pass = i / PER_PASS, j = i % PER_PASS;
    if (j > 8 && test_uniform(rng) < 0.25)
    {
      /* The same place and depth as an earlier particle of the pass. */
      const int k = pass * PER_PASS + (int)(test_uniform(rng) * j);
      memcpy(p->xyz + 3 * i, p->xyz + 3 * k, 3 * sizeof(float));
    }
    else
      for (int c = 0; c < 3; c++)
        p->xyz[3 * i + c] = (float)test_range(rng, -0.95, 0.95);
    p->scalar[i] = (float)test_uniform(rng);
    for (int c = 0; c < 3; c++)
      p->normal[3 * i + c] = (float)test_range(rng, -1, 1);
  }
}

static void view_init(pbvr_splat_view* v, const unsigned char* lut, const float* scene)
{
  memset(v, 0, sizeof *v);
  v->width = W;
  v->height = H;
  /* Perspective-like: w = 1.5 - 0.5 z, so sides and depths vary. */
  for (int k = 0; k < 4; k++)
    v->mcdc[5 * k] = v->mcvc[5 * k] = 1.0;
  v->mcdc[14] = -0.5;
  v->mcdc[15] = 1.5;
  for (int k = 0; k < 3; k++)
    v->normal_matrix[4 * k] = 1.0;
  v->seed = 7;
  v->shading = 1;
  v->ambient = 0.3f;
  v->diffuse = 0.6f;
  v->max_side = 8;
  v->lut = lut;
  v->lut_size = 16;
  v->lut_range[1] = 1.0;
  v->scene_depth = scene;
}

/* Rank k's share of pass r: the particles [lo, hi) of the pass. */
static int64_t share_lo(int k, int ranks)
{
  return (int64_t)PER_PASS * k / ranks;
}

/* Rank k's blocks: the first half of its share of each pass in one block,
 * the rest in another (so a rank's order is block 0's then block 1's). */
typedef struct rank_blocks
{
  float xyz[2][3 * PASSES * PER_PASS];
  float scalar[2][PASSES * PER_PASS];
  float normal[2][3 * PASSES * PER_PASS];
  int64_t offsets[2][PASSES + 1];
  pbvr_splat_block b[2];
} rank_blocks;

static void split(const particles* p, int k, int ranks, rank_blocks* rb)
{
  const int64_t lo = share_lo(k, ranks), hi = share_lo(k + 1, ranks), mid = (lo + hi) / 2;
  const int64_t from[2] = { lo, mid }, to[2] = { mid, hi };
  for (int j = 0; j < 2; j++)
  {
    int64_t n = 0;
    for (int r = 0; r < PASSES; r++)
    {
      rb->offsets[j][r] = n;
      for (int64_t i = r * PER_PASS + from[j]; i < r * PER_PASS + to[j]; i++, n++)
      {
        memcpy(rb->xyz[j] + 3 * n, p->xyz + 3 * i, 3 * sizeof(float));
        rb->scalar[j][n] = p->scalar[i];
        memcpy(rb->normal[j] + 3 * n, p->normal + 3 * i, 3 * sizeof(float));
      }
    }
    rb->offsets[j][PASSES] = n;
    pbvr_splat_block* b = &rb->b[j];
    memset(b, 0, sizeof *b);
    b->xyz = rb->xyz[j];
    b->scalar = rb->scalar[j];
    b->normal = rb->normal[j];
    b->rgb_components = 3;
    b->offsets = rb->offsets[j];
    b->R = PASSES;
    b->side_at_unit_w = 3.0f;
  }
}

static rank_blocks blocks_of[5];
static particles all;

/* The frame composited from `ranks` ranks, in batches of `batch` passes;
 * exact (when not NULL): its exact sums too. */
static void composite(const pbvr_splat_view* v, int ranks, int threads, int batch, float* sum,
  float* depth, uint64_t* exact)
{
  const int64_t pixels = (int64_t)W * H;
  pbvr_composite* band[5];
  for (int b = 0; b < ranks; b++)
  {
    band[b] = pbvr_composite_new(pbvr_band_start(b, pixels, ranks), pbvr_band_start(b + 1, pixels, ranks));
    CHECK(band[b] != NULL);
  }
  for (int first = 0; first < PASSES; first += batch)
  {
    pbvr_splat_hit* sorted[5];
    int64_t counts[5][5], n[5];
    for (int k = 0; k < ranks; k++)
    {
      pbvr_splat_hit* hits;
      CHECK_INT(pbvr_splat_hits(NULL, v, blocks_of[k].b, 2, first, batch, threads, &hits, &n[k], NULL), 0);
      for (int64_t i = 0; i < n[k]; i++)
        CHECK(hits[i].pass >= first && hits[i].pass < first + batch && (i == 0 || hits[i].pass >= hits[i - 1].pass));
      sorted[k] = malloc((size_t)(n[k] + 1) * sizeof *sorted[k]);
      pbvr_hits_by_band(hits, n[k], pixels, ranks, sorted[k], counts[k]);
      free(hits);
    }
    for (int b = 0; b < ranks; b++)
    {
      const pbvr_splat_hit* lists[5];
      int64_t m[5];
      for (int k = 0; k < ranks; k++)
      {
        int64_t at = 0;
        for (int c = 0; c < b; c++)
          at += counts[k][c];
        lists[k] = sorted[k] + at;
        m[k] = counts[k][b];
        for (int64_t i = 0; i < m[k]; i++)
          CHECK(lists[k][i].pixel >= pbvr_band_start(b, pixels, ranks) &&
            lists[k][i].pixel < pbvr_band_start(b + 1, pixels, ranks));
      }
      pbvr_composite_add(band[b], lists, m, ranks);
    }
    for (int k = 0; k < ranks; k++)
      free(sorted[k]);
  }
  for (int b = 0; b < ranks; b++)
  {
    for (int64_t q = pbvr_band_start(b, pixels, ranks); q < pbvr_band_start(b + 1, pixels, ranks); q++)
    {
      pbvr_composite_sums(band[b], q, sum + 4 * q, depth + q);
      if (exact)
        memcpy(exact + PBVR_SPLAT_EXACT * q, pbvr_composite_exact(band[b], q),
          PBVR_SPLAT_EXACT * sizeof *exact);
    }
    pbvr_composite_free(band[b]);
  }
}

int main(void)
{
  /* Bands. */
  for (int bands = 1; bands <= 7; bands++)
    for (int64_t pixels = 1; pixels <= 50; pixels++)
    {
      CHECK(pbvr_band_start(0, pixels, bands) == 0 && pbvr_band_start(bands, pixels, bands) == pixels);
      for (int64_t q = 0; q < pixels; q++)
      {
        const int b = (int)(q * bands / pixels);
        CHECK(pbvr_band_start(b, pixels, bands) <= q && q < pbvr_band_start(b + 1, pixels, bands));
      }
    }
  {
    pbvr_splat_hit h[6], s[6];
    int64_t counts[3];
    const uint32_t px[6] = { 9, 0, 5, 3, 8, 1 };
    for (int i = 0; i < 6; i++)
    {
      memset(&h[i], 0, sizeof h[i]);
      h[i].pixel = px[i];
      h[i].pass = (uint16_t)i;
    }
    pbvr_hits_by_band(h, 6, 10, 3, s, counts); /* bands [0, 4), [4, 7), [7, 10) */
    CHECK(counts[0] == 3 && counts[1] == 1 && counts[2] == 2);
    const int order[6] = { 1, 3, 5, 2, 0, 4 };
    for (int i = 0; i < 6; i++)
      CHECK_INT(s[i].pass, order[i]);
  }

  test_rng rng = { 20261216 };
  make(&all, &rng);
  unsigned char lut[4 * 16];
  for (int k = 0; k < 16; k++)
  {
    lut[4 * k] = (unsigned char)(16 * k);
    lut[4 * k + 1] = (unsigned char)(255 - 16 * k);
    lut[4 * k + 2] = (unsigned char)(80 + 8 * k);
    lut[4 * k + 3] = 255;
  }
  static float scene[W * H];
  for (int q = 0; q < W * H; q++)
    scene[q] = (q % W) < W / 3 ? 0.55f : 1.0f;
  float* want = malloc(4 * W * H * sizeof(float));
  float* want_depth = malloc(W * H * sizeof(float));
  float* got = malloc(4 * W * H * sizeof(float));
  float* got_depth = malloc(W * H * sizeof(float));
  for (int with_scene = 0; with_scene < 2; with_scene++)
  {
    pbvr_splat_view v;
    view_init(&v, lut, with_scene ? scene : NULL);
    /* The reference: every particle, rank order within each pass, is what
     * one rank holding the ranks' blocks in rank order draws. */
    for (int ranks = 1; ranks <= 5; ranks += ranks == 3 ? 2 : 1)
    {
      for (int k = 0; k < ranks; k++)
        split(&all, k, ranks, &blocks_of[k]);
      pbvr_splat_block reference[10];
      for (int k = 0; k < ranks; k++)
        memcpy(reference + 2 * k, blocks_of[k].b, sizeof blocks_of[k].b);
      int64_t drawn = 0;
      CHECK_INT(pbvr_splat(NULL, &v, reference, 2 * ranks, PASSES, 2, want, want_depth, &drawn), 0);
      CHECK(drawn == PASSES * PER_PASS);
      int64_t hit_pixels = 0;
      for (int q = 0; q < W * H; q++)
        hit_pixels += want[4 * q + 3] > 0;
      CHECK(hit_pixels > W * H / 2);
      for (int threads = 1; threads <= 2; threads++)
        for (int batch = 1; batch <= PASSES; batch += batch == 1 ? 4 : 7)
        {
          memset(got, 0x7F, 4 * W * H * sizeof(float));
          memset(got_depth, 0x7F, W * H * sizeof(float));
          composite(&v, ranks, threads, batch, got, got_depth, NULL);
          CHECK_MSG(memcmp(got, want, 4 * W * H * sizeof(float)) == 0 &&
              memcmp(got_depth, want_depth, W * H * sizeof(float)) == 0,
            "scene %d, %d ranks, %d threads, batches of %d: not pbvr_splat's frame", with_scene,
            ranks, threads, batch);
        }
      /* The exact sums (the progressive passes add to them), the spread
       * Σ (r + g + b)² included: pbvr_splat_accumulate's, bit for bit. */
      const size_t n = (size_t)PBVR_SPLAT_EXACT * W * H;
      uint64_t* want_exact = calloc(n, sizeof *want_exact);
      uint64_t* got_exact = calloc(n, sizeof *got_exact);
      CHECK_INT(pbvr_splat_accumulate(NULL, &v, reference, 2 * ranks, 0, PASSES, 2, want_exact, NULL), 0);
      composite(&v, ranks, 2, 5, got, got_depth, got_exact);
      CHECK_MSG(memcmp(got_exact, want_exact, n * sizeof *got_exact) == 0,
        "scene %d, %d ranks: the composited exact sums are not pbvr_splat_accumulate's", with_scene, ranks);
      free(want_exact);
      free(got_exact);
    }
    /* The tie rule is what decides: the higher rank winning ties gives
     * another frame (so the test can tell). */
    {
      const int ranks = 2;
      for (int k = 0; k < ranks; k++)
        split(&all, k, ranks, &blocks_of[k]);
      pbvr_splat_block reversed[4];
      memcpy(reversed, blocks_of[1].b, sizeof blocks_of[1].b);
      memcpy(reversed + 2, blocks_of[0].b, sizeof blocks_of[0].b);
      CHECK_INT(pbvr_splat(NULL, &v, reversed, 4, PASSES, 1, want, want_depth, NULL), 0);
      composite(&v, ranks, 1, PASSES, got, got_depth, NULL);
      CHECK(memcmp(got, want, 4 * W * H * sizeof(float)) != 0);
    }
  }
  free(want);
  free(want_depth);
  free(got);
  free(got_depth);
  PBVR_TEST_END();
}

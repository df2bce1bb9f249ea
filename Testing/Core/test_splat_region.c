/* Passes drawn for a part of a frame (pbvr_splat.h: view.open,
 * pbvr_splat_noisy_tiles, pbvr_splat_open_tiles, passes_at), on a 48 x 40
 * view in tiles of 8 (6 x 5 tiles), R = 32 passes of 500 random particles
 * each over a scene of grey 0.25, the particles denser and darker on the
 * left, so that the left's pixels are noisier:
 *
 * - after K = 16 passes, the tiles with a pixel above the target are
 *   marked noisy (the target: the 99th percentile of the errors) exactly where a pixel's pbvr_splat_pixel_error says so,
 *   and a tile is open exactly where a noisy tile lies in the 3 x 3
 *   around it (both kinds of tile occur), whether it was open or closed;
 * - passes K .. R - 1 drawn with the open pixels add to the sums of the
 *   open pixels only: there the sums are, integer for integer, those of
 *   the R passes drawn at once, elsewhere those of the K passes;
 * - the noise with each pixel's passes (passes_at) is the percentile of
 *   each pixel's error at its own passes, and the noisy tiles are marked by
 *   each pixel's error at its own passes;
 * - several ranks' marks joined: a tile marked by either half of the shown
 *   pixels is marked as by all of them.
 */
#include "pbvr_splat.h"
#include "pbvr_test.h"
#include "pbvr_test_splat.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { W = 48, H = 40, TILE = 8, TX = 6, TY = 5, R = 32, K = 16, N = 500 };

static uint64_t state = 777;
static double uniform(void)
{
  return pbvr_test_uniform(&state);
}

static int noisy_near(const unsigned char* noisy, int tx, int ty)
{
  for (int y = ty - 1; y <= ty + 1; y++)
    for (int x = tx - 1; x <= tx + 1; x++)
      if (x >= 0 && y >= 0 && x < TX && y < TY && noisy[y * TX + x])
        return 1;
  return 0;
}

int main(void)
{
  pbvr_splat_view v;
  pbvr_test_identity_view(&v, W, H, 3);
  const size_t P = (size_t)W * H;
  float* xyz = malloc(sizeof(float) * 3 * N * R);
  unsigned char* rgb = malloc(3 * N * R);
  int64_t off[R + 1];
  for (int r = 0; r <= R; r++)
    off[r] = (int64_t)r * N;
  for (int i = 0; i < N * R; i++)
  {
    const double u = uniform();
    xyz[3 * i] = (float)(2.0 * u * u - 1.0); /* more on the left */
    xyz[3 * i + 1] = (float)(2.0 * uniform() - 1.0);
    xyz[3 * i + 2] = (float)(1.8 * uniform() - 0.9);
    const unsigned char g = (unsigned char)(255.0 * (u < 0.3 ? 0.3 * uniform() : 0.2 + 0.1 * uniform()));
    rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = g;
  }
  float* scene = malloc(sizeof(float) * P);
  for (size_t q = 0; q < P; q++)
    scene[q] = 0.25f;
  pbvr_splat_block b = { .xyz = xyz, .rgb = rgb, .rgb_components = 3, .offsets = off, .R = R,
    .side_at_unit_w = 1.5f };
  const size_t bytes = sizeof(uint64_t) * PBVR_SPLAT_EXACT * P;
  uint64_t *first = calloc(1, bytes), *all = calloc(1, bytes), *part = calloc(1, bytes);
  pbvr_splat_workspace* ws = pbvr_splat_workspace_new();
  CHECK_INT(pbvr_splat_accumulate(ws, &v, &b, 1, 0, K, 2, first, NULL), 0);
  CHECK_INT(pbvr_splat_accumulate(ws, &v, &b, 1, 0, R, 2, all, NULL), 0);
  memcpy(part, first, bytes);

  /* The noisy tiles after K passes, against each pixel's error. */
  double errors[W * H];
  size_t covered = pbvr_splat_pixel_errors(first, scene, NULL, NULL, P, K, errors);
  qsort(errors, covered, sizeof(double), pbvr_test_compare_doubles);
  const double target = errors[covered * 99 / 100]; /* the top 1 %: both kinds of tile */
  unsigned char noisy[TX * TY] = { 0 }, want[TX * TY] = { 0 };
  pbvr_splat_noisy_tiles(first, scene, NULL, NULL, W, H, TILE, K, target, noisy);
  for (size_t q = 0; q < P; q++)
    if (first[PBVR_SPLAT_EXACT * q + 3] > 0 &&
      pbvr_splat_pixel_error(first + PBVR_SPLAT_EXACT * q, scene[q], K) > target)
      want[(q / W / TILE) * TX + (q % W) / TILE] = 1;
  CHECK(memcmp(noisy, want, sizeof noisy) == 0);
  /* Two ranks' shares (rows of even and odd pixels) joined. */
  unsigned char* shown = malloc(P);
  unsigned char joined[TX * TY] = { 0 };
  for (int half = 0; half < 2; half++)
  {
    for (size_t q = 0; q < P; q++)
      shown[q] = (unsigned char)((q % 2) == (size_t)half);
    pbvr_splat_noisy_tiles(first, scene, NULL, shown, W, H, TILE, K, target, joined);
  }
  CHECK(memcmp(joined, noisy, sizeof noisy) == 0);

  unsigned char open_tiles[TX * TY], open[W * H];
  for (int t = 0; t < TX * TY; t++)
    open_tiles[t] = (unsigned char)(t % 2); /* open or closed before: the same after */
  const size_t left = pbvr_splat_open_tiles(noisy, W, H, TILE, open_tiles, open);
  size_t opened = 0;
  for (int ty = 0; ty < TY; ty++)
    for (int tx = 0; tx < TX; tx++)
    {
      const int t = ty * TX + tx;
      CHECK_INT(open_tiles[t], noisy_near(noisy, tx, ty));
      opened += open_tiles[t];
    }
  CHECK_INT((int)left, (int)opened);
  CHECK(left > 0 && left < TX * TY);
  for (size_t q = 0; q < P; q++)
    CHECK_INT(open[q], open_tiles[(q / W / TILE) * TX + (q % W) / TILE]);

  /* Passes K .. R - 1 where the frame is open. */
  v.open = open;
  CHECK_INT(pbvr_splat_accumulate(ws, &v, &b, 1, K, R - K, 2, part, NULL), 0);
  int sums_ok = 1;
  int32_t passes_at[W * H];
  for (size_t q = 0; q < P; q++)
  {
    const uint64_t* want_e = (open[q] ? all : first) + PBVR_SPLAT_EXACT * q;
    sums_ok &= memcmp(part + PBVR_SPLAT_EXACT * q, want_e, sizeof(uint64_t) * PBVR_SPLAT_EXACT) == 0;
    passes_at[q] = open[q] ? R : K;
  }
  CHECK_MSG(sums_ok, "open pixels hold the R passes' sums, closed ones the K passes'");
  size_t c = 0;
  for (size_t q = 0; q < P; q++)
    if (part[PBVR_SPLAT_EXACT * q + 3] > 0)
      errors[c++] = pbvr_splat_pixel_error(part + PBVR_SPLAT_EXACT * q, scene[q], passes_at[q]);
  qsort(errors, c, sizeof(double), pbvr_test_compare_doubles);
  size_t c2 = 0;
  CHECK_DBL(pbvr_splat_noise(part, scene, passes_at, P, R, 0.95, &c2), errors[(size_t)ceil(0.95 * c) - 1]);
  CHECK_INT((int)c2, (int)c);
  unsigned char noisy2[TX * TY] = { 0 }, want2[TX * TY] = { 0 };
  pbvr_splat_noisy_tiles(part, scene, passes_at, NULL, W, H, TILE, R, target, noisy2);
  for (size_t q = 0; q < P; q++)
    if (part[PBVR_SPLAT_EXACT * q + 3] > 0 &&
      pbvr_splat_pixel_error(part + PBVR_SPLAT_EXACT * q, scene[q], passes_at[q]) > target)
      want2[(q / W / TILE) * TX + (q % W) / TILE] = 1;
  CHECK(memcmp(noisy2, want2, sizeof noisy2) == 0);

  pbvr_splat_workspace_free(ws);
  free(xyz);
  free(rgb);
  free(scene);
  free(first);
  free(all);
  free(part);
  free(shown);
  PBVR_TEST_END();
}

/* The noise left in a frame (pbvr_splat_noise, pbvr_splat_pixel_error)
 * against the spread measured over independent frames.
 *
 * F = 300 frames of R = 16 passes on a 32 x 32 view, each pass 600
 * particles at uniformly random positions and depths with random greys,
 * over a scene of grey 0.25 (a pass that keeps no particle at a pixel shows
 * the scene there). For each pixel, the mean over the frames of the
 * estimated squared standard error of the frame's mean (from that frame's
 * passes alone) is compared with the variance of the frame's mean measured
 * over the frames: averaged over the pixels, the two agree within 5 %
 * (the measured variance's own relative error there is about
 * sqrt(2 / 299) / sqrt(1024), 0.25 %; the estimate is unbiased).
 * pbvr_splat_noise is the percentile of the pixel errors over the covered
 * pixels (checked at 0.5 and 1 against a sort), and -1 below 2 passes.
 */
#include "pbvr_splat.h"
#include "pbvr_test.h"
#include "pbvr_test_splat.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { W = 32, H = 32, R = 16, N = 600, F = 300 };

static uint64_t state = 12345;
static double uniform(void)
{
  return pbvr_test_uniform(&state);
}

int main(void)
{
  pbvr_splat_view v;
  pbvr_test_identity_view(&v, W, H, 1);
  const size_t P = (size_t)W * H;
  float* xyz = malloc(sizeof(float) * 3 * N * R);
  unsigned char* rgb = malloc(3 * N * R);
  int64_t off[R + 1];
  for (int r = 0; r <= R; r++)
    off[r] = (int64_t)r * N;
  float* scene = malloc(sizeof(float) * P);
  for (size_t q = 0; q < P; q++)
    scene[q] = 0.25f;
  uint64_t* exact = malloc(sizeof(uint64_t) * PBVR_SPLAT_EXACT * P);
  double* sum_m = calloc(P, sizeof(double));
  double* sum_m2 = calloc(P, sizeof(double));
  double* sum_est2 = calloc(P, sizeof(double));
  double* errors = malloc(sizeof(double) * P);
  pbvr_splat_workspace* ws = pbvr_splat_workspace_new();
  for (int frame = 0; frame < F; frame++)
  {
    for (int i = 0; i < N * R; i++)
    {
      xyz[3 * i] = (float)(2.0 * uniform() - 1.0);
      xyz[3 * i + 1] = (float)(2.0 * uniform() - 1.0);
      xyz[3 * i + 2] = (float)(1.8 * uniform() - 0.9);
      const unsigned char g = (unsigned char)(255.0 * uniform());
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = g;
    }
    pbvr_splat_block b = { .xyz = xyz, .rgb = rgb, .rgb_components = 3, .offsets = off, .R = R,
      .side_at_unit_w = 1.0f };
    memset(exact, 0, sizeof(uint64_t) * PBVR_SPLAT_EXACT * P);
    CHECK_INT(pbvr_splat_accumulate(ws, &v, &b, 1, 0, R, 2, exact, NULL), 0);
    size_t covered = 0;
    for (size_t q = 0; q < P; q++)
    {
      const uint64_t* e = exact + PBVR_SPLAT_EXACT * q;
      const double misses = R - (double)e[3];
      /* The frame's mean grey in 8-bit levels, scene included. */
      const double m =
        ((double)(e[0] + e[1] + e[2]) / (3.0 * 65535.0) + misses * 0.25) / R * 255.0;
      sum_m[q] += m;
      sum_m2[q] += m * m;
      const double se = pbvr_splat_pixel_error(e, scene[q], R);
      sum_est2[q] += se * se;
      if (e[3] > 0)
        errors[covered++] = se;
    }
    if (frame == 0)
    {
      size_t c2 = 0;
      CHECK_DBL(pbvr_splat_noise(exact, scene, NULL, P, 1, 0.5, &c2), -1.0);
      qsort(errors, covered, sizeof(double), pbvr_test_compare_doubles);
      CHECK_DBL(pbvr_splat_noise(exact, scene, NULL, P, R, 1.0, &c2), errors[covered - 1]);
      CHECK_INT(c2, covered);
      CHECK_DBL(pbvr_splat_noise(exact, scene, NULL, P, R, 0.5, &c2), errors[(covered + 1) / 2 - 1]);
      CHECK(covered > P / 2);
      /* The errors of the pixels shown (every other one: a rank's share),
       * and their percentile, as the ranks gather them. */
      unsigned char* shown = malloc(P);
      double* some = malloc(P * sizeof *some);
      size_t want = 0;
      for (size_t q = 0; q < P; q++)
      {
        shown[q] = (unsigned char)(q % 2);
        want += shown[q] && exact[PBVR_SPLAT_EXACT * q + 3] > 0;
      }
      const size_t got = pbvr_splat_pixel_errors(exact, scene, NULL, shown, P, R, some);
      CHECK(got == want && got > 0);
      for (size_t i = 0, q = 0; q < P; q++)
        if (shown[q] && exact[PBVR_SPLAT_EXACT * q + 3] > 0)
          CHECK_DBL(some[i++], pbvr_splat_pixel_error(exact + PBVR_SPLAT_EXACT * q, scene[q], R));
      const double top = pbvr_splat_percentile(some, got, 1.0);
      for (size_t i = 1; i < got; i++)
        CHECK(some[i - 1] <= some[i]); /* sorted */
      CHECK_DBL(top, some[got - 1]);
      CHECK_DBL(pbvr_splat_percentile(some, got, 0.0), some[0]);
      CHECK_DBL(pbvr_splat_percentile(some, 0, 0.5), 0.0);
      free(shown);
      free(some);
    }
  }
  double est = 0.0, measured = 0.0;
  for (size_t q = 0; q < P; q++)
  {
    est += sum_est2[q] / F;
    measured += (sum_m2[q] - sum_m[q] * sum_m[q] / F) / (F - 1);
  }
  est /= (double)P;
  measured /= (double)P;
  printf("squared standard error of the mean: estimated %.4f, measured %.4f levels^2 (ratio %.4f)\n",
    est, measured, est / measured);
  CHECK_MSG(fabs(est / measured - 1.0) <= 0.05, "estimate %.4f vs measured %.4f", est, measured);
  pbvr_splat_workspace_free(ws);
  free(xyz);
  free(rgb);
  free(scene);
  free(exact);
  free(sum_m);
  free(sum_m2);
  free(sum_est2);
  free(errors);
  PBVR_TEST_END();
}

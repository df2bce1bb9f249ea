/* Per-pass depth compositing of several ranks' pass images, and the sums
 * of the composited passes: the frame that pbvr_splat makes of all the
 * ranks' particles together, made from each rank's own.
 *
 * Each rank draws its own particles' passes (pbvr_splat_hits: the pixels
 * each pass kept, nothing else). The image is cut into bands of pixels, one
 * a rank (pbvr_band_start); a rank receives every rank's hits in its band
 * and composites each pass: at every pixel the nearest hit wins, on a tie
 * the lower rank's (within a rank, pbvr_splat's rule: the first drawn).
 * With the particles of every pass in rank order, that is exactly the pass
 * pbvr_splat draws of all of them, and the sums here, integers as there,
 * are its sums bit for bit. */
#ifndef PBVR_COMPOSITE_H
#define PBVR_COMPOSITE_H

#include "pbvr_splat.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The first pixel of band b (0 <= b <= bands) of an image of `pixels`:
 * ceil(b pixels / bands); pixel q is in band floor(q bands / pixels). */
int64_t pbvr_band_start(int b, int64_t pixels, int bands);

/* Sorts hits by band, stably: sorted (n of them) holds band 0's hits, then
 * band 1's, ...; counts (bands of them) how many each. */
void pbvr_hits_by_band(const pbvr_splat_hit* hits, int64_t n, int64_t pixels, int bands,
  pbvr_splat_hit* sorted, int64_t* counts);

/* The passes composited so far over the pixels [lo, hi). */
typedef struct pbvr_composite pbvr_composite;
pbvr_composite* pbvr_composite_new(int64_t lo, int64_t hi);
void pbvr_composite_free(pbvr_composite* c);
/* The bytes it holds (68 a pixel). */
int64_t pbvr_composite_bytes(const pbvr_composite* c);

/* Composites the passes of `ranks` hit lists (hits[k]: n[k] hits of rank k,
 * in pass order, pixels within [lo, hi)) and adds each composited pass to
 * the sums. A pass is whole in one call. */
void pbvr_composite_add(pbvr_composite* c, const pbvr_splat_hit* const* hits, const int64_t* n,
  int ranks);

/* Pixel q's sums (lo <= q < hi) as pbvr_splat writes them: 4 floats of sum
 * and one of depth_sum. Returns the passes that hit it. */
int64_t pbvr_composite_sums(const pbvr_composite* c, int64_t q, float* sum4, float* depth);

/* Pixel q's exact sums (PBVR_SPLAT_EXACT integers, pbvr_splat_accumulate's
 * form): what progressive passes add to. */
const uint64_t* pbvr_composite_exact(const pbvr_composite* c, int64_t q);

#ifdef __cplusplus
}
#endif

#endif

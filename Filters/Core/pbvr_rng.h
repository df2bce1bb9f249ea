/* Counter-based random numbers.
 *
 * Every draw is a pure function of (seed, cell key, stream, counter): the
 * generator is SplitMix64 (Steele, Lea and Flood 2014), whose n-th output is
 * mix(base + n * golden), with base derived from the key. No state is shared
 * between cells or threads, so a cell's particles depend on nothing but its
 * own key, whatever the thread count, rank count or cell order.
 *
 * Streams: one cell uses PBVR_STREAM_COUNT for the decisions that fix its
 * particle count (rounding, Monte Carlo points) and PBVR_STREAM_PLACE for the
 * particles themselves, so the count and the placement (made in the same
 * visit of the cell) do not depend on each other's draws. LAYERED's shift of the
 * pre-generated box for pass r of a cell is the stream PBVR_STREAM_SHIFT +
 * 4 r, so it depends on (seed, key, r) alone.
 *
 * Independent passes (every method but the paper's layered mode): pass r's
 * count is rounded with the r-th draw of the cell's PBVR_STREAM_ROUND
 * (read by position, pbvr_rng_uniform_at), and its particles are placed
 * from the stream PBVR_STREAM_PASS_PLACE + 4 r: a pass depends on
 * (seed, key, r) alone, whichever passes are sampled with it.
 */
#ifndef PBVR_RNG_H
#define PBVR_RNG_H

#include <stddef.h>
#include <stdint.h>

enum
{
  PBVR_STREAM_COUNT = 1,
  PBVR_STREAM_PLACE = 2,
  PBVR_STREAM_PREGEN = 3,
  PBVR_STREAM_SHIFT = 4,      /* + 4 r: 0 mod 4 */
  PBVR_STREAM_ROUND = 5,      /* 1 mod 4, above COUNT */
  PBVR_STREAM_PASS_PLACE = 6  /* + 4 r: 2 mod 4, above PLACE */
};

typedef struct pbvr_rng
{
  uint64_t state;
} pbvr_rng;

static inline uint64_t pbvr_mix64(uint64_t z)
{
  z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
  z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
  return z ^ (z >> 31);
}

/* The stream of (seed, key, stream): its base is a hash of the three. */
static inline pbvr_rng pbvr_rng_make(uint64_t seed, uint64_t key, uint64_t stream)
{
  pbvr_rng r;
  r.state = pbvr_mix64(pbvr_mix64(seed ^ UINT64_C(0x6A09E667F3BCC909)) ^ key) +
    stream * UINT64_C(0xD1B54A32D192ED03);
  r.state = pbvr_mix64(r.state);
  return r;
}

static inline uint64_t pbvr_rng_next(pbvr_rng* r)
{
  r->state += UINT64_C(0x9E3779B97F4A7C15);
  return pbvr_mix64(r->state);
}

/* Uniform in [0, 1), 53 bits. (Converted through int64_t: a signed
 * conversion is one instruction, an unsigned one a branchy sequence.) */
static inline double pbvr_rng_uniform(pbvr_rng* r)
{
  return (double)(int64_t)(pbvr_rng_next(r) >> 11) * 0x1.0p-53;
}

/* The n-th draw (from 0) of the stream as pbvr_rng_uniform makes it,
 * without making the n before it (SplitMix64's outputs are positional). */
static inline double pbvr_rng_uniform_at(const pbvr_rng* r, uint64_t n)
{
  const uint64_t z = pbvr_mix64(r->state + (n + 1) * UINT64_C(0x9E3779B97F4A7C15));
  return (double)(int64_t)(z >> 11) * 0x1.0p-53;
}

/* Uniform integer in [0, n), n > 0, without bias (Lemire 2019). */
static inline uint32_t pbvr_rng_below(pbvr_rng* r, uint32_t n)
{
  uint64_t m = (pbvr_rng_next(r) >> 32) * (uint64_t)n;
  uint32_t low = (uint32_t)m;
  if (low < n)
  {
    uint32_t threshold = (uint32_t)(-n) % n;
    while (low < threshold)
    {
      m = (pbvr_rng_next(r) >> 32) * (uint64_t)n;
      low = (uint32_t)m;
    }
  }
  return (uint32_t)(m >> 32);
}

/* m of the n entries of a, uniformly without replacement, moved to a[0, m)
 * (a partial Fisher-Yates shuffle; any order of a in, a uniform subset out). */
static inline void pbvr_rng_choose(pbvr_rng* r, uint32_t* a, size_t n, size_t m)
{
  for (size_t j = 0; j < m; ++j)
  {
    size_t pick = j + pbvr_rng_below(r, (uint32_t)(n - j));
    uint32_t c = a[pick];
    a[pick] = a[j];
    a[j] = c;
  }
}

#endif

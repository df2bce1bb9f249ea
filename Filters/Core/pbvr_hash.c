#include "pbvr_hash.h"

#include "pbvr_rng.h"

#include <stdlib.h>
#include <string.h>

#include <omp.h>

#define P1 UINT64_C(0x9E3779B185EBCA87)
#define P2 UINT64_C(0xC2B2AE3D27D4EB4F)

static inline uint64_t rotl(uint64_t x, int r)
{
  return (x << r) | (x >> (64 - r));
}

/* One word into a lane: a bijection of the word and of the lane. */
static inline uint64_t lane(uint64_t a, uint64_t w)
{
  return rotl(a + w * P2, 31) * P1;
}

static inline uint64_t word_at(const unsigned char* p)
{
  uint64_t w;
  memcpy(&w, p, sizeof(w));
  return w;
}

/* Block `b` of `n` bytes at p: four lanes over its 32-byte runs, the words
 * left over and the zero-padded tail in the first lane, then the lanes
 * mixed one after the other. */
static uint64_t hash_block(const unsigned char* p, size_t n, uint64_t b)
{
  uint64_t a[4] = { P1 + b, P2 ^ b, rotl(P1, 17) - b, rotl(P2, 41) + (b << 1) };
  size_t i = 0;
  for (; i + 32 <= n; i += 32)
    for (int k = 0; k < 4; ++k)
      a[k] = lane(a[k], word_at(p + i + 8 * (size_t)k));
  for (; i + 8 <= n; i += 8)
    a[0] = lane(a[0], word_at(p + i));
  if (i < n)
  {
    unsigned char tail[8] = { 0 };
    memcpy(tail, p + i, n - i);
    a[0] = lane(a[0], word_at(tail));
  }
  uint64_t h = pbvr_mix64(a[0]);
  for (int k = 1; k < 4; ++k)
    h = pbvr_mix64(h ^ a[k]);
  return h;
}

uint64_t pbvr_hash_combine(uint64_t h, uint64_t v)
{
  return pbvr_mix64(h ^ pbvr_mix64(v + P1));
}

uint64_t pbvr_hash_bytes(const void* data, size_t bytes, uint64_t seed, int threads)
{
  const unsigned char* p = (const unsigned char*)data;
  const size_t nblocks = (bytes + PBVR_HASH_BLOCK - 1) / PBVR_HASH_BLOCK;
  uint64_t* blocks = nblocks >= 16 && threads != 1 ? malloc(sizeof(uint64_t) * nblocks) : NULL;
  if (blocks) /* the blocks apart, then chained in order as below */
  {
    const int nthreads = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(nthreads)
    for (size_t b = 0; b < nblocks; ++b)
    {
      const size_t first = b * PBVR_HASH_BLOCK;
      const size_t n = bytes - first < PBVR_HASH_BLOCK ? bytes - first : PBVR_HASH_BLOCK;
      blocks[b] = hash_block(p + first, n, (uint64_t)b);
    }
  }
  uint64_t h = pbvr_hash_combine(seed, (uint64_t)bytes);
  for (size_t b = 0; b < nblocks; ++b)
  {
    const size_t first = b * PBVR_HASH_BLOCK;
    const size_t n = bytes - first < PBVR_HASH_BLOCK ? bytes - first : PBVR_HASH_BLOCK;
    h = pbvr_mix64(h ^ (blocks ? blocks[b] : hash_block(p + first, n, (uint64_t)b)));
  }
  free(blocks);
  return pbvr_mix64(h + P2);
}

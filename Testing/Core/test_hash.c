/* The 64-bit hash of bytes (pbvr_hash.h) that tells a kept mesh whether a
 * new grid has its points and cells:
 *
 * - the same bytes hash alike, wherever they lie (eight alignments);
 * - every one of the 8,192 bits of a 1 KiB buffer, flipped alone, changes
 *   the hash (guaranteed: one word differs), and so does each of 4,000
 *   bits of a 5.3 MB buffer, one at random in each 4,000th of it (81 blocks and a tail of 3 bytes);
 *   no two of these 12,193 hashes are equal;
 * - the hash of the 5.3 MB buffer is the same for 1, 2, 3, 7 threads and
 *   the default;
 * - a trailing zero byte, another seed, two blocks swapped, the lengths
 *   0 to 40 of one buffer: each hashes differently;
 * - pbvr_hash_combine depends on both its values and their order.
 * Prints the throughput of one thread and of the default count on the 43
 * MB of a million tets.
 */
#include "pbvr_hash.h"
#include "pbvr_test.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

static int compare_u64(const void* a, const void* b)
{
  const uint64_t x = *(const uint64_t*)a, y = *(const uint64_t*)b;
  return x < y ? -1 : x > y;
}

/* Whether the n hashes are all distinct (sorts them). */
static int distinct(uint64_t* h, size_t n)
{
  qsort(h, n, sizeof(uint64_t), compare_u64);
  for (size_t i = 1; i < n; ++i)
    if (h[i] == h[i - 1])
      return 0;
  return 1;
}

static void fill(unsigned char* p, size_t n, uint64_t seed)
{
  test_rng r = { seed };
  for (size_t i = 0; i < n; ++i)
    p[i] = (unsigned char)(test_next(&r) >> 56);
}

/* The same bytes at eight alignments; every bit of a small buffer. */
static size_t small_buffer(uint64_t* hashes)
{
  enum { N = 1024 };
  unsigned char* store = malloc(N + 16);
  unsigned char base[N];
  fill(base, N, 1);
  const uint64_t h = pbvr_hash_bytes(base, N, 0, 1);
  for (size_t shift = 0; shift < 8; ++shift)
  {
    memcpy(store + shift, base, N);
    CHECK_MSG(pbvr_hash_bytes(store + shift, N, 0, 1) == h, "alignment %zu", shift);
  }
  size_t n = 0;
  hashes[n++] = h;
  for (size_t bit = 0; bit < 8 * N; ++bit)
  {
    base[bit / 8] ^= (unsigned char)(1u << (bit % 8));
    hashes[n++] = pbvr_hash_bytes(base, N, 0, 1);
    base[bit / 8] ^= (unsigned char)(1u << (bit % 8));
  }
  free(store);
  return n;
}

/* Random bits of a large buffer, and its hash for any thread count. */
static size_t large_buffer(uint64_t* hashes, unsigned char* big, size_t N)
{
  const uint64_t h = pbvr_hash_bytes(big, N, 7, 1);
  const int counts[] = { 2, 3, 7, 0 };
  for (int k = 0; k < 4; ++k)
    CHECK_MSG(pbvr_hash_bytes(big, N, 7, counts[k]) == h, "%d threads", counts[k]);
  size_t n = 0;
  test_rng r = { 99 };
  const size_t stride = 8 * N / 4000; /* a bit in each stride: no bit twice */
  for (size_t i = 0; i < 4000; ++i)
  {
    const size_t bit = i * stride + (size_t)(test_next(&r) % stride);
    big[bit / 8] ^= (unsigned char)(1u << (bit % 8));
    hashes[n++] = pbvr_hash_bytes(big, N, 7, 2);
    big[bit / 8] ^= (unsigned char)(1u << (bit % 8));
  }
  CHECK(pbvr_hash_bytes(big, N, 7, 2) == h); /* restored */
  return n;
}

/* What else must change it. */
static void other_inputs(unsigned char* big, size_t N)
{
  const uint64_t h = pbvr_hash_bytes(big, N, 7, 0);
  unsigned char* longer = calloc(N + 1, 1);
  memcpy(longer, big, N);
  CHECK(pbvr_hash_bytes(longer, N + 1, 7, 0) != h);
  CHECK(pbvr_hash_bytes(big, N, 8, 0) != h);
  memcpy(longer, big + PBVR_HASH_BLOCK, PBVR_HASH_BLOCK); /* blocks 0 and 1 swapped */
  memcpy(longer + PBVR_HASH_BLOCK, big, PBVR_HASH_BLOCK);
  memcpy(longer + 2 * PBVR_HASH_BLOCK, big + 2 * PBVR_HASH_BLOCK, N - 2 * PBVR_HASH_BLOCK);
  CHECK(pbvr_hash_bytes(longer, N, 7, 0) != h);
  free(longer);
  uint64_t lengths[41];
  for (size_t n = 0; n <= 40; ++n)
    lengths[n] = pbvr_hash_bytes(n ? big : NULL, n, 7, 1);
  CHECK_MSG(distinct(lengths, 41), "lengths 0 to 40 of one buffer");
  CHECK(pbvr_hash_combine(1, 2) != pbvr_hash_combine(2, 1));
  CHECK(pbvr_hash_combine(1, 2) != pbvr_hash_combine(1, 3));
  CHECK(pbvr_hash_combine(1, 2) != pbvr_hash_combine(0, 2));
}

/* The hash's speed on the bytes of a million tets of a tets-only grid (43
 * bytes a tet: points, connectivity, offsets, types), fresh memory beyond
 * the caches: best of 20, one thread and the default count. */
static void throughput(void)
{
  const size_t N = 43000000;
  unsigned char* p = malloc(N);
  fill(p, N, 3);
  const int counts[] = { 1, 0 };
  for (int k = 0; k < 2; ++k)
  {
    volatile uint64_t sink = 0;
    double best = 1e30;
    for (int rep = 0; rep < 20; ++rep)
    {
      const double t0 = omp_get_wtime();
      sink ^= pbvr_hash_bytes(p, N, (uint64_t)rep, counts[k]);
      const double s = omp_get_wtime() - t0;
      best = s < best ? s : best;
    }
    printf("%d thread(s): %.1f GB/s, %.2f ms per million tets (%.0f MB)\n",
      counts[k] ? counts[k] : omp_get_max_threads(), N / best * 1e-9, 1e3 * best, N * 1e-6);
  }
  free(p);
}

int main(void)
{
  const size_t N = 81 * PBVR_HASH_BLOCK + 3;
  unsigned char* big = malloc(N);
  fill(big, N, 2);
  uint64_t* hashes = malloc(sizeof(uint64_t) * 12193);
  size_t n = small_buffer(hashes);
  CHECK_INT(n, 8193);
  n += large_buffer(hashes + n, big, N);
  CHECK_MSG(distinct(hashes, n), "the %zu hashes of flipped bits are distinct", n);
  other_inputs(big, N);
  throughput();
  free(hashes);
  free(big);
  PBVR_TEST_END();
}

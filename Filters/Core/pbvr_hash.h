/* A 64-bit hash of bytes, to tell whether a grid's points and cells are
 * those a kept mesh was made from without keeping a copy of them
 * (vtkPBVRKeptMeshStructure.h).
 *
 * The bytes are cut into blocks of PBVR_HASH_BLOCK bytes, each hashed on
 * its own: its 8-byte words go round four lanes, a word w changing a lane
 * a into rotl(a + w P2, 31) P1 (P1, P2 odd), the lanes are mixed into one
 * word with SplitMix64's finaliser, and the block's place in the sequence
 * with it; the last block's trailing bytes (fewer than 8) are read as a
 * zero-padded word, and the length is mixed in, so a trailing zero byte
 * counts. The blocks' hashes are then chained in their order. OpenMP
 * threads hash blocks apart (from 16 blocks on), so the result is the same
 * for any thread count.
 *
 * Each step is a bijection of the word it reads and of the state before
 * it, so two inputs of the same length that differ in one 8-byte word (one
 * bit, say) always hash differently. Otherwise the hash of unrelated inputs
 * behaves as a random 64-bit value: two different inputs collide with odds
 * of about 2^-64 (5.4e-20) per comparison. It is not a cryptographic hash:
 * inputs made on purpose to collide can be found.
 *
 * Cost (test_hash prints it): 20 GB/s on one core of the project's 2-core
 * machine, 35 GB/s on both: 2.1 ms (1.2 ms) per million tets of a
 * tets-only grid, whose points, connectivity, offsets and cell types take
 * 43 bytes a tet (docs/static-mesh.md).
 */
#ifndef PBVR_HASH_H
#define PBVR_HASH_H

#include <stddef.h>
#include <stdint.h>

#define PBVR_HASH_BLOCK ((size_t)1 << 16)

/* The hash of `bytes` bytes at `data` (NULL when bytes is 0), starting from
 * `seed` (a hash of what came before, or any value), with `threads` OpenMP
 * threads (0: the default; the result does not depend on it). */
uint64_t pbvr_hash_bytes(const void* data, size_t bytes, uint64_t seed, int threads);

/* `h` followed by the value `v`: the hash of a sequence of values. */
uint64_t pbvr_hash_combine(uint64_t h, uint64_t v);

#endif

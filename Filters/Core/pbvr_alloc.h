/* Large arrays written once: output particles, per-cell counts, the
 * pre-generated particles and their index, the mesh's index. On Linux they are asked for
 * transparent huge pages, which cuts the first-touch page faults (a quarter
 * of the filling time on a virtual machine, half of pre-generating 800,000
 * particles) by 512 times. The memory is released with free(). */
#ifndef PBVR_ALLOC_H
#define PBVR_ALLOC_H

#include <stdlib.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

static inline void* pbvr_alloc_large(size_t bytes)
{
  const size_t huge = (size_t)2 << 20;
  if (bytes < 2 * huge)
    return malloc(bytes);
  void* p = NULL;
  size_t rounded = (bytes + huge - 1) / huge * huge;
  if (posix_memalign(&p, huge, rounded) != 0)
    return NULL;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);
#endif
  return p;
}

#endif

#include "stereocast/process_memory.h"

#include <cstdlib>  // defines __GLIBC__ where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace stereocast {

void keep_freed_memory() {
#if defined(__GLIBC__)
  // 32 MiB is the largest mmap threshold glibc accepts on 64-bit systems; setting it also
  // stops the threshold's own adjustment.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  // Larger blocks from the heap as well: a mapping of their own would be fresh pages again.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace stereocast

#include "engine/core/memory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace mt {

void KeepFreedMemory() {
#if defined(__GLIBC__)
  // Trim only when 256 MiB lie free at the top, and grow the heap 64 MiB at
  // a time; blocks of up to 64 MiB come from the heap, not from mmap (whose
  // pages are fresh, and faulted in, every time).
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
#endif
}

}  // namespace mt

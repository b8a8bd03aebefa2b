// The process's allocator settings, shared by the command line and the
// benchmarks that time what it does.
#pragma once

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace brvean {

// Keep freed memory in the process: calibration, sweeps and identification
// build and drop matrices of tens of MB hundreds of times, and on this class
// of machine fresh pages (mmap + first-touch faults, ~7 us a page) cost more
// than the arithmetic on them (Ma Tau Wai identify, bench_identify: auto
// 1.69 -> 1.36 s). Peak memory about the same (bench_identify's maximum
// resident set 315 -> 332 MB); the rest is returned at exit.
inline void KeepFreedMemory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace brvean

#include "debrisflow/core/parallel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace debrisflow {

namespace {
// Fluids at rest carry velocities and accelerations near zero; denormal floats would make
// every operation on them ~100x slower. Flush them to zero on every thread.
void flush_denormals_to_zero() {
#if defined(__SSE__)
    _mm_setcsr(_mm_getcsr() | 0x8040);  // FTZ | DAZ
#endif
}
}  // namespace

void flush_denormals_on_every_thread() {
#ifdef _OPENMP
#pragma omp parallel
    flush_denormals_to_zero();
#endif
    flush_denormals_to_zero();
}

void set_thread_count(int threads) {
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
#else
    (void)threads;
#endif
    flush_denormals_on_every_thread();
}

int thread_count() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

}  // namespace debrisflow

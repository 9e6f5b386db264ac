#pragma once
// The one place OpenMP appears in debrisflow (cf. SPHinXsys' particle_for).
// Every loop body writes only its own outputs, and reductions are order-independent (max, min) or summed in a fixed order (parallel_sum), so
// the results do not depend on the schedule or the thread count: parallel_for and parallel_max
// use a static schedule, parallel_blocks a dynamic one over independent blocks.
#include <cstddef>
#include <functional>
#include <vector>

namespace debrisflow {

/// Threads used by parallel_for (0 = OpenMP default); also flushes denormals on every thread.
void set_thread_count(int threads);
/// Sets flush-to-zero and denormals-are-zero on every thread of the parallel loops (the solver
/// does at every step).
void flush_denormals_on_every_thread();
int thread_count();

/// Calls body(i) for i in [0, n) in parallel.
template <class Body>
void parallel_for(std::size_t n, const Body& body) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) body(static_cast<std::size_t>(i));
}

/// Calls body(begin, end) over fixed-size blocks of [0, n) in parallel (dynamic schedule:
/// blocks are independent, each writes only its own outputs, so the result does not depend on
/// which thread ran which block).
template <class Body>
void parallel_blocks(std::size_t n, std::size_t block, const Body& body) {
    const std::ptrdiff_t nb = static_cast<std::ptrdiff_t>((n + block - 1) / block);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::ptrdiff_t b = 0; b < nb; ++b) {
        const std::size_t begin = static_cast<std::size_t>(b) * block;
        const std::size_t end = begin + block < n ? begin + block : n;
        body(begin, end);
    }
}

/// Maximum of f(i) over [0, n) (returns init when n = 0). Max is order-independent.
template <class F>
double parallel_max(std::size_t n, double init, const F& f) {
    double result = init;
#pragma omp parallel for schedule(static) reduction(max : result)
    for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
        const double v = f(static_cast<std::size_t>(i));
        if (v > result) result = v;
    }
    return result;
}

/// Sum of f(i) over [0, n) by fixed blocks of 4096, each summed in order and the blocks' sums
/// added in order: the same bits whatever the schedule and the thread count. `partials` is the
/// caller's scratch (it allocates only when it grows).
template <class F>
double parallel_sum(std::size_t n, std::vector<double>& partials, const F& f) {
    constexpr std::size_t kBlock = 4096;
    partials.resize((n + kBlock - 1) / kBlock);
    parallel_for(partials.size(), [&](std::size_t b) {
        const std::size_t end = (b + 1) * kBlock < n ? (b + 1) * kBlock : n;
        double s = 0.0;
        for (std::size_t i = b * kBlock; i < end; ++i) s += f(i);
        partials[b] = s;
    });
    double s = 0.0;
    for (double v : partials) s += v;
    return s;
}

/// Minimum of f(i) over [0, n) (returns init when n = 0): the maximum of -f, negated (exact).
template <class F>
double parallel_min(std::size_t n, double init, const F& f) {
    return -parallel_max(n, -init, [&](std::size_t i) { return -f(i); });
}

}  // namespace debrisflow

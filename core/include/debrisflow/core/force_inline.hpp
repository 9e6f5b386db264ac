#pragma once
// Pair functors run once per neighbour pair (or block of lanes): they must be inlined into the
// scan loops of NeighbourSearch and simd::for_each_block.
#if defined(__GNUC__)
#define DEBRISFLOW_INLINE __attribute__((always_inline))
#else
#define DEBRISFLOW_INLINE
#endif

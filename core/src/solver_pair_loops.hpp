#pragma once
// The pair loops' shared pieces, for the solver's translation units (solver.cpp, the implicit
// viscous solve in viscous_implicit.cpp): the screening of a block of candidates and the
// traversal of every pair with a fluid particle (groups of cell slabs, two colours, see
// Solver::colour_groups()). Internal to core/.
#include "debrisflow/core/parallel.hpp"
#include "debrisflow/core/simd.hpp"
#include "debrisflow/core/solver.hpp"

namespace debrisflow {

namespace pair_loops {

using simd::MaskV;
using simd::RealV;
namespace stdx = simd::stdx;

// One block of candidates, screened: the offsets x_i - x_j, r^2, the partner's fluid flag and
// the lanes that make a pair (inside the support; every candidate is a partner of a kind the
// scan wants, see for_each_pair_range()).
struct BlockPairs {
    RealV dx, dy, dz, r2, fluid_j;
    MaskV m;
};
template <class Block>
DEBRISFLOW_INLINE inline BlockPairs screen_block(const Block& b, Real qx, Real qy, Real qz, Real s2,
                                                 const Real* x, const Real* y, const Real* z, const Real* fluid) {
    BlockPairs p;
    p.dx = qx - b.load(x);
    p.dy = qy - b.load(y);
    p.dz = qz - b.load(z);
    p.r2 = p.dx * p.dx + p.dy * p.dy + p.dz * p.dz;
    p.fluid_j = b.load(fluid);  // 1 fluid, 0 boundary
    p.m = (p.r2 < s2) && b.valid();
    return p;
}

// The velocity gradient's pair terms (docs/model.md (12)) for a block: L_ab += V_j (u_j - u_i)_a
// (grad_i W)_b into i's lanes li, and the same tensor with V_i into the partners' rows L (grad_j W
// = -grad_i W and u_i - u_j flip together); du = u_i - u_j, f the kernel's gradient factor, not
// across a free-slip bed (slip: 1 for its particles, or null). Pass 1 and the implicit solve's
// gradient both sum it.
template <class Block>
DEBRISFLOW_INLINE inline void add_velocity_gradient(const Block& b, const BlockPairs& p, const RealV& f, const RealV (&du)[3],
                                                    const RealV& volj, Real voli, const Real* slip, RealV (&li)[9],
                                                    Real* const (&L)[9]) {
    RealV gw[3] = {-f * p.dx, -f * p.dy, -f * p.dz};
    if (slip) {  // not across a free-slip bed: the rheology does not see it
        const RealV keep = RealV(1) - b.load(slip);
        for (auto& g : gw) g *= keep;
    }
    for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) {
            const RealV t = du[r] * gw[q];
            li[3 * r + q] += volj * t;
            b.add_to(L[3 * r + q], voli * t);
        }
}

}  // namespace pair_loops

// body(i, cache): the RowCache holds the stencil rows of the cell last visited by this thread
// (a group's particles come a cell at a time).
template <class Body>
void Solver::for_each_group_parallel(const Body& body) const {
    for (const auto& colour : group_colours_)
        parallel_blocks(colour.size(), 1, [&](std::size_t c0, std::size_t c1) {
            PairCaches cache;
            for (std::size_t c = c0; c < c1; ++c)
                for (std::size_t k = colour[c].first; k < colour[c].second; ++k) body(active_[k], cache);
        });
}

// The pairs of fluid particle i: its fluid partners in its half stencil of search_ (centre row:
// j > i) and its boundary partners in its whole stencil of wall_search_. Over all fluid
// particles every pair with a fluid particle comes once; boundary copies never scan
// (boundary-boundary pairs add nothing: walls do not move). Each range holds one kind of
// partner only. range(begin, end, qx, qy, qz) gets absolute indices.
template <class Range>
void Solver::for_each_pair_range(std::size_t i, PairCaches& cache, const Range& range) const {
    const Real *x = ps_.x.data(), *y = ps_.y.data(), *z = ps_.z.data();
    const auto nf = static_cast<std::uint32_t>(n_fluid_);
    search_.for_each_half_range(i, x, y, z, cache.fluid, range);
    wall_search_.for_each_range_at(search_.cell_coords(search_.cell_of_point(i)), x[i], y[i], z[i], cache.walls,
                                   [&](std::uint32_t b, std::uint32_t e, Real qx, Real qy, Real qz)
                                       DEBRISFLOW_INLINE { range(nf + b, nf + e, qx, qy, qz); });
}

}  // namespace debrisflow

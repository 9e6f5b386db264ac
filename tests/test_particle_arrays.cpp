// The particle set: the lattice builder fills boxes and tanks without overlap; the field storage: large arrays start at different offsets within a page (so the
// pair loops' loads and stores at one index do not alias in the low address bits), on cache-line
// boundaries, and behave as plain vectors.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <set>

#include "debrisflow/core/particle_builder.hpp"
#include "debrisflow/core/particles.hpp"
#include "debrisflow/core/real_array.hpp"

using namespace debrisflow;

TEST(ParticleArrays, ConsecutivePagesGetDistinctLineAlignedOffsets) {
    std::set<std::uintptr_t> in_page;
    for (std::uintptr_t page = 1000; page < 1061; ++page) {
        const std::uintptr_t base = page * 4096 + 16;  // what malloc gives for an mmap'ed block
        const std::size_t off = SpreadAllocator<Real>::start_offset(base);
        EXPECT_GE(off, sizeof(void*));            // room for the header
        EXPECT_LE(off, std::size_t(4096 + 64));   // within the slack allocate() adds
        EXPECT_EQ((base + off) % 64, 0u);         // vector blocks stay line-aligned
        in_page.insert((base + off) % 4096);
    }
    EXPECT_EQ(in_page.size(), 61u);  // 61 consecutive pages: 61 different starts within a page
}

TEST(ParticleArrays, LargeAndSmallArraysBehaveAsVectors) {
    RealArray big(200000), small(100);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % 64, 0u);
    std::iota(big.begin(), big.end(), Real(0));
    std::iota(small.begin(), small.end(), Real(0));
    RealArray copy = big;
    copy.resize(300000, Real(1));  // reallocation through the allocator keeps the content
    EXPECT_FLOAT_EQ(copy[199999], Real(199999));
    EXPECT_FLOAT_EQ(copy[299999], Real(1));
    RealArray scratch;
    std::vector<std::uint32_t> order(big.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(order.size() - 1 - i);
    permute_array(big, order, scratch);
    EXPECT_FLOAT_EQ(big.front(), Real(199999));
    EXPECT_FLOAT_EQ(big.back(), Real(0));
    EXPECT_FLOAT_EQ(small[99], Real(99));
}

TEST(ParticleBuilder, LatticeFillsBoxesWithoutOverlapAndTankCoversCorners) {
    ParticleBuilder b(0.1, 1000.0);
    const std::size_t walls = b.add_tank(Box{{0, 0, 0}, {1, 1, 1}}, 2, {true, true, true, true, true, false}, 0);
    const std::size_t fluid = b.add_fluid(Box{{-0.2, -0.2, -0.2}, {1.0, 1.0, 0.5}}, {0, 0, 0});
    // tank: 2 layers around a 10 x 10 x 10 box, open top: (14 x 14 - 10 x 10) x 10 sides + 14 x 14 x 2 floor
    EXPECT_EQ(walls, (14u * 14u - 100u) * 10u + 14u * 14u * 2u);
    // fluid box overlaps the walls: only the free lattice points inside the tank are filled
    EXPECT_EQ(fluid, 10u * 10u * 5u);
    EXPECT_NEAR(b.particles().total_mass(), (walls + fluid) * 1000.0 * 1e-3, 1e-6);
}

#pragma once
#include <array>

namespace debrisflow {

/// Axis-aligned simulation box; particles may not leave it along non-periodic axes.
struct Domain {
    std::array<double, 3> lo{0.0, 0.0, 0.0};
    std::array<double, 3> hi{1.0, 1.0, 1.0};
    std::array<bool, 3> periodic{false, false, false};
    double length(int axis) const { return hi[axis] - lo[axis]; }
};

}  // namespace debrisflow

#pragma once
#include <array>

namespace debrisflow {

/// Axis-aligned simulation box. Along non-periodic axes a fluid particle that leaves it stops
/// the run as unstable, or, with outflow = true (open boundaries, e.g. the edge of a terrain
/// area), is removed and its mass counted as outflow.
struct Domain {
    std::array<double, 3> lo{0.0, 0.0, 0.0};
    std::array<double, 3> hi{1.0, 1.0, 1.0};
    std::array<bool, 3> periodic{false, false, false};
    bool outflow = false;
    double length(int axis) const { return hi[axis] - lo[axis]; }
};

}  // namespace debrisflow

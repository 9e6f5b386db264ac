#include "debrisflow/core/kernel.hpp"

#include <stdexcept>

namespace debrisflow {

KernelType kernel_from_name(const std::string& name) {
    if (name == "wendland" || name == "wendland_c2") return KernelType::WendlandC2;
    if (name == "cubic_spline") return KernelType::CubicSpline;
    throw std::invalid_argument("unknown kernel '" + name + "' (expected \"wendland\" or \"cubic_spline\")");
}

std::string kernel_name(KernelType type) {
    return type == KernelType::WendlandC2 ? "wendland" : "cubic_spline";
}

}  // namespace debrisflow

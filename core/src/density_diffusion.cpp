#include "debrisflow/core/density_diffusion.hpp"

#include <stdexcept>

namespace debrisflow {

DensityDiffusion density_diffusion_from_name(const std::string& name) {
    if (name == "none") return DensityDiffusion::None;
    if (name == "molteni") return DensityDiffusion::MolteniColagrossi;
    if (name == "fourtakas") return DensityDiffusion::Fourtakas;
    throw std::invalid_argument("unknown density diffusion '" + name +
                                "' (expected \"none\", \"molteni\" or \"fourtakas\")");
}

std::string density_diffusion_name(DensityDiffusion d) {
    switch (d) {
        case DensityDiffusion::None: return "none";
        case DensityDiffusion::MolteniColagrossi: return "molteni";
        case DensityDiffusion::Fourtakas: return "fourtakas";
    }
    return "none";
}

}  // namespace debrisflow

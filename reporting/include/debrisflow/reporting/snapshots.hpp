#pragma once
// Particle snapshots for ParaView: VTK XML PolyData (.vtp) and the .pvd collection, written
// atomically (atomic_file.hpp).
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/core/particles.hpp"
#include "debrisflow/core/real.hpp"

namespace debrisflow {

/// A per-particle array that is not a particle field (a solver output such as mu_eff).
struct NamedField {
    std::string name;
    const RealArray* values;  // current particle order; shorter arrays give 0 for the rest
};

/// Particle snapshot as VTK XML PolyData (.vtp, binary, zlib-compressed), written with the VTK
/// library: every particle field (positions as the points, velocity as a vector, the others by
/// their names) and the given outputs.
/// `map_origin` (terrain runs: the local frame's origin) goes into the file's field data as
/// "map_origin_m": map coordinates = point + map_origin (a Transform filter in ParaView).
void write_particles_vtp(const std::string& path, const ParticleSet& ps, const std::vector<NamedField>& outputs,
                         const std::array<double, 3>& map_origin = {0.0, 0.0, 0.0});

/// ParaView collection file listing (time, relative file) pairs as part 0; a non-empty
/// `static_file` is listed as part 1 of every time (a block that does not change).
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries,
               const std::string& static_file = "");

}  // namespace debrisflow

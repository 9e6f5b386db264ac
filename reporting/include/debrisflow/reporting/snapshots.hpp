#pragma once
// Particle snapshots for ParaView: VTK XML PolyData (.vtp) and the .pvd collection, written
// atomically (atomic_file.hpp).
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/core/particles.hpp"
#include "debrisflow/core/real.hpp"
#include "debrisflow/terrain/columns.hpp"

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

/// The terrain and the structures on it once, as a surface (VTK XML PolyData, quads between
/// neighbouring columns of the area of interest): at each column the top of its boundary
/// particles, the ground or a structure's crest, in the snapshots' local frame (field data
/// "map_origin_m" as for the particles); point data "elevation_m" (map elevation) and "body"
/// (the body id of the column's top particle, 0 the terrain), field data "body_names".
void write_surface_vtp(const std::string& path, const ColumnGrid& columns, const ParticleSet& boundary,
                       const std::vector<std::string>& body_names);

/// ParaView collection file listing (time, relative file) pairs as part 0; each of
/// `static_files` is listed as a further part of every time (blocks that do not change).
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries,
               const std::vector<std::string>& static_files = {});

}  // namespace debrisflow

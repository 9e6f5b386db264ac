#pragma once
// [terrain], [release], [[check_dam]], [[platform]], [[basin]] of a case file (private to the
// scenarios library): reads the DEM and the vector layers, checks every structure, edits the
// terrain and builds all particles (see docs/case-file.md).
#include <string>

#include "toml_section.hpp"

namespace debrisflow {

/// Fills c.terrain, c.solver.domain and the scene's particles; c.solver.dp, h() and rho0 must
/// be set. Throws CaseError naming the file and key, also when the particles and columns would
/// need more than `memory_limit_bytes` (checked before they are allocated; 0: no limit).
void load_terrain_scene(const toml::table& root, const std::string& file, CaseDefinition& c, double memory_limit_bytes);

/// The boundary particles of a scene (terrain, then the structures' bodies), built again from
/// its columns and structures: the same particles every time.
ParticleSet scene_boundary_particles(const TerrainScene& t);

}  // namespace debrisflow

#pragma once
// Case files (TOML) for box-built cases: domain, gravity, material, sound speed, numerics,
// fluid boxes, walls and output. Every key is checked; errors name the file, the key and what
// is expected. See data-samples/verification/*.toml and docs/case-file.md.
#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/core/particle_builder.hpp"
#include "debrisflow/core/solver.hpp"
#include "debrisflow/reporting/monitors.hpp"
#include "debrisflow/scenarios/run_watch.hpp"
#include "debrisflow/structures/scene.hpp"

namespace debrisflow {

/// A bad case file: the message names the file, the key and what was expected.
class CaseError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct FluidBlock {
    Box box;
    std::array<double, 3> velocity{0, 0, 0};
    bool hydrostatic = false;
};

struct WallBlock {
    std::string name;
    enum class Type { Box, Tank } type = Type::Box;
    Box box;  // solid box, or the tank's inner (fluid) volume
    int layers = 0;
    std::array<bool, 6> sides{true, true, true, true, true, false};
};

struct OutputOptions {
    double end_time = 1.0;        // [s]
    double interval = 0.1;        // snapshot interval [s]
    int series_every_steps = 1;   // time-series row every N steps
    bool snapshots = true;
    RestRule rest;                // when the debris counts as at rest; stop_at_rest ends the run then
};

/// A case on a DEM ([terrain], [release], [[check_dam]], [[platform]], [[basin]]): the whole
/// scene (structures/scene.hpp) is built when the case is loaded, so errors surface before a
/// run and the particle counts are known.
struct CaseDefinition {
    std::string source;  // file path (for messages)
    std::vector<std::string> overrides;  // the --set values applied (matrix groups: theirs too)
    std::string name;
    SolverConfig solver;
    std::vector<FluidBlock> fluids;
    std::vector<WallBlock> walls;
    OutputOptions output;
    MonitorSpec monitors;
    std::shared_ptr<const TerrainScene> terrain;  // terrain cases only
    double sound_u_max_ms = 0;  // [sound] u_max as given (0: the sound speed came another way)
    // A hash of everything the case was read from: its tables after the overrides and the
    // structures a matrix group leaves out, and the bytes of every file it names (DEM, layers,
    // hydrographs). Two cases with the same inputs have the same one (summary.json "inputs";
    // a matrix refuses a completed group whose inputs changed).
    std::string inputs_fingerprint;
    std::vector<std::string> input_files;  // the case file and every file it names (absolute)
    std::vector<std::string> body_names() const;
    /// What the monitors of a run of this case need to know.
    MonitorContext monitor_context() const;
};

/// Parses and validates a case file; throws CaseError. `overrides` are "table.key=value" with a
/// TOML value (e.g. "numerics.dp=0.01"), applied before validation, so they are checked too.
/// `without` (scenario matrices): leave out these [[check_dam]], [[platform]] and [[basin]]
/// entries (by name; an unknown name is an error) and the pressure points on them.
/// `max_memory_bytes` (0: the memory available): the particle counts and the memory are
/// estimated before anything large is allocated, and a case above the limit is a CaseError
/// naming dp, the estimate and the dp that fits (memory_limit.hpp).
CaseDefinition load_case(const std::string& path, const std::vector<std::string>& overrides = {},
                         const std::vector<std::string>* without = nullptr, double max_memory_bytes = 0);
/// Same, from TOML text (`source` names it in messages and anchors relative paths).
CaseDefinition parse_case(const std::string& text, const std::string& source,
                          const std::vector<std::string>& overrides = {},
                          const std::vector<std::string>* without = nullptr, double max_memory_bytes = 0);

/// The key an override "table.key=value" sets ("table.key"; the whole text if it has no '=').
inline std::string override_key(const std::string& o) { return o.substr(0, o.find('=')); }

/// Throws CaseError if the output folder `out_dir` holds one of `inputs` (a case's or a matrix's
/// input files): a run writes its results there and could overwrite it (`--out .` in the inputs'
/// folder). `option` names the folder in the message ("--out").
void check_out_dir_holds_no_input(const std::vector<std::string>& inputs, const std::string& out_dir, const std::string& option);

/// The depth of flow a case expects: the tallest fluid block along -g, or on terrain the
/// tallest release, surge or inflow column. It sets the default sound speed
/// (Cs = beta sqrt(g h_max)) and the overburden of the yield-stiffness estimate below.
double expected_flow_depth(const CaseDefinition& c);

/// How far the time step leaves the yield stress at rest unresolved. With
/// `numerics.viscous_limit = "rate_dependent"` the step leaves the yield part of mu_eff out of
/// its viscous limit (docs/performance.md); at rest that part tends to tau_y m (HBP, modified
/// HBP at the overburden rho0 |g| depth of the bed), and the explicit limit of that viscosity,
/// viscous_number h^2 rho0 / mu_eff, can lie far below the acoustic step cfl h / Cs.
struct YieldStiffness {
    double depth_m = 0;           // expected_flow_depth()
    double mu_at_rest_pa_s = 0;   // mu_eff as gd -> 0 at the bed's overburden (capped at mu_max)
    double dt_yield_s = 0;        // its explicit viscous limit
    double dt_step_s = 0;         // the step the run takes at rest: min(dt_max, cfl h / Cs)
    double ratio = 0;             // dt_step / dt_yield
};
/// The estimate where the step exceeds the limit (ratio > 1) under the rate-dependent limit;
/// nothing for laws without a yield stress, under viscous_limit = "apparent", or where it holds.
std::optional<YieldStiffness> yield_stiffness(const CaseDefinition& c);
/// The warning that names it, what it does to the figures and what would resolve it.
std::string yield_stiffness_warning(const YieldStiffness& y);

/// Values that are legal but look like a unit mistake, each a warning naming the file, the key,
/// the value and the unit the key takes: a friction angle (material.phi_deg) above 0 and under
/// kPhiLooksLikeRadiansDeg (radians? pi/2 = 1.57), a cohesion (material.c) above 0 and under
/// kCohesionLooksLikeKpaPa (kPa?) (the value, key and unit of these two come from
/// rheology_parameters()); a release or surge deeper on average than kReleaseDepthLooksLikeCmM
/// (cm? debris-flow releases are 0.5-10 m deep), a [sound] u_max above kSpeedLooksLikeCmPerS
/// (cm/s? debris flows run at 1-30 m/s, rock avalanches up to about 100 m/s), a map's
/// inundation depth over kInundationDepthLooksLikeCmM (cm? hazard maps use 0.1-0.5 m).
/// build_particles() adds them to its warnings.
constexpr double kPhiLooksLikeRadiansDeg = 1.6, kCohesionLooksLikeKpaPa = 10.0;
constexpr double kReleaseDepthLooksLikeCmM = 50.0, kSpeedLooksLikeCmPerS = 100.0, kInundationDepthLooksLikeCmM = 5.0;
std::vector<std::string> unit_warnings(const CaseDefinition& c);

/// What cannot take effect as the case plans the run, each a warning naming the file and the
/// key: a [[surge]] that starts at or after output.end_time (it never enters); the part of an
/// [[inflow]]'s hydrograph after output.end_time (what never enters, in m3 and as a share); a
/// time window longer than the run (monitors.discharge_window, loads.filter_window,
/// output.rest_duration with stop_at_rest); gravity with an upward component in a box case; a
/// sound speed under kMinSoundOverShallowWave sqrt(g h) for the expected flow depth h; on
/// terrain, a [[section]] whose line runs within kSectionAcrossMinDeg of the fall line at its
/// middle (where the ground falls at least kSectionFlatSlope), a monitors.flow_path that ends
/// higher than it starts. build_particles() adds them to its warnings.
constexpr double kMinSoundOverShallowWave = 3.0, kSectionAcrossMinDeg = 30.0, kSectionFlatSlope = 0.02;
std::vector<std::string> plan_warnings(const CaseDefinition& c);

/// Builds the particles (walls first, fluid on free lattice points; its warnings: unit_warnings(),
/// the yield's stiffness against the step, fluid boxes that lose particles).
ParticleSet build_particles(const CaseDefinition& c, std::vector<std::string>* warnings = nullptr);
/// The fluid of terrain surge k (TerrainScene::surges, in start order) at rest with hydrostatic
/// density, with ids after every particle of build_particles() and of the surges before it (the
/// ground under it is not pre-loaded: it takes the load when the surge starts).
ParticleSet build_surge_particles(const CaseDefinition& c, std::size_t k);
/// The place `place` of terrain inflow i's band (Inflow::slots) in local coordinates.
std::array<double, 3> inflow_place(const CaseDefinition& c, std::size_t i, std::size_t place);
/// A slab of terrain inflow i (TerrainScene::inflows): a particle at each of `places` (indexes
/// into Inflow::slots), hydrostatic below the slab's top in each column, moving downstream at
/// the stream's velocity along the ground, with ids from the inflow's range (inflow_ids()) + first.
ParticleSet build_inflow_slab(const CaseDefinition& c, std::size_t i, std::size_t first, const std::vector<std::size_t>& places);
/// The ids [first, end) reserved for the slabs of inflow i.
std::pair<std::uint32_t, std::uint32_t> inflow_ids(const CaseDefinition& c, std::size_t i);

}  // namespace debrisflow

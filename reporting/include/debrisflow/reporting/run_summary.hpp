#pragma once
// The figures of one run (summary.json): written by the run, read by the matrix comparison and
// the reports. The JSON keys are spelt only in run_summary.cpp (to_json / from_json); every
// other place reads and writes the typed fields. Units are in the field names.
#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/reporting/design_loads.hpp"

#include <nlohmann/json_fwd.hpp>

namespace debrisflow {

using MapPoint = std::array<double, 2>;  // map coordinates [m]

/// N -> kN, Pa -> kPa: the unit the reports and the GIS layers give loads in.
inline std::optional<double> kilo(const std::optional<double>& v) { return v ? std::optional<double>(*v / 1e3) : std::nullopt; }

struct SectionSummary {
    std::string name;
    double peak_discharge_m3s = 0, time_of_peak_s = 0, volume_m3 = 0, threshold_m3s = 0;
    double max_flow_depth_m = 0, max_velocity_ms = 0;  // largest flow depth and mean velocity across it
    std::optional<double> arrival_time_s;  // none: the front never reached the threshold
    // the peak of Q filtered by a centred moving average over the window (the counts of
    // particles crossing in one sampling interval are noisy; a gauge averages too)
    std::optional<double> filtered_peak_discharge_m3s, time_of_filtered_peak_s, discharge_window_s;
};

/// A pressure point's peak (sampled); a sensor (a stated area) adds its area, the face area its
/// particles cover and the peak of its reading filtered with the load-cell window.
struct PressurePointSummary {
    std::string name;
    double peak_pressure_Pa = 0, time_of_peak_s = 0;
    std::optional<double> area_m2, covered_area_m2, filtered_peak_pressure_Pa, time_of_filtered_peak_s;
};

/// A check dam's load against the design formulas (docs/model.md "Design loads"): the SPH
/// face-normal force filtered like a load cell, the approaching flow measured by the dam's own
/// section upstream, each formula's force and the SPH / formula ratio.
struct DesignLoadSummary {
    double filter_window_s = 0, filtered_peak_force_N = 0, time_of_filtered_peak_s = 0;
    std::string approach_section;
    double approach_distance_m = 0, approach_time_s = 0;  // the sample of the approach's largest momentum flux
    ApproachFlow approach;
    double face_pressure_Pa = 0;  // filtered peak force / (approach depth x width): over the loaded face
    struct Formula {
        FormulaLoad load;
        double force_ratio = 0;  // SPH filtered peak force / the formula's force
    };
    std::vector<Formula> formulas;
};

/// A structure's loads (solid bodies) and retention; platforms carry retention only.
struct StructureSummary {
    std::string name, type;
    std::optional<double> peak_force_N, peak_pressure_Pa, time_of_peak_s, time_of_peak_pressure_s, face_area_m2;
    std::optional<double> retained_volume_m3, mean_deposit_depth_m;
    std::vector<PressurePointSummary> pressure_points;
    std::optional<DesignLoadSummary> design;  // check dams in terrain cases
};

struct ReleaseSummary {
    std::size_t particles = 0;
    double area_m2 = 0, depth_m = 0, requested_volume_m3 = 0, realised_volume_m3 = 0, max_height_m = 0;
};

/// A structure as built (terrain cases).
struct BuiltSummary {
    std::string name, type;
    std::optional<int> body;  // solid bodies only
    std::size_t particles = 0;
    double crest_elevation_m = 0, thickness_m = 0;
    std::optional<double> face_area_m2;          // check dams
    std::optional<MapPoint> downstream_normal;   // check dams
    std::optional<double> target_elevation_m, cut_m3, fill_m3;  // platforms and basins
};

struct TerrainSummary {
    std::string dem, crs;
    std::array<double, 3> origin_m{0, 0, 0};  // simulation = map - origin
    std::size_t columns = 0, terrain_particles = 0;
    std::array<int, 2> terrain_layers{0, 0};
    ReleaseSummary release;
    std::vector<BuiltSummary> structures;
    std::vector<std::string> warnings;
};

struct MapsSummary {
    std::map<std::string, std::string> files;  // map name -> path relative to the run folder
    std::string crs;
    double cell_m = 0, inundation_depth_m = 0;
};

struct IntensityAreas {
    double low_m2 = 0, medium_m2 = 0, high_m2 = 0;
};

struct ProtectedZoneSummary {
    std::string name;
    double inundated_area_m2 = 0;
    std::vector<MapPoint> polygon;
};

/// One release of the event: [release] (start 0) and each [[surge]].
struct SurgeSummary {
    std::string name;
    double start_s = 0;
    std::size_t particles = 0;
    double requested_volume_m3 = 0, volume_m3 = 0;  // asked for; realised (N dp^3)
    bool started = false;                           // within the run
};

/// An inflow: its hydrograph's volume, the part due by the end of the run, what entered.
struct InflowSummary {
    std::string name;
    double hydrograph_volume_m3 = 0, due_volume_m3 = 0, injected_volume_m3 = 0;
    double peak_discharge_m3s = 0, velocity_ms = 0;  // the stream's velocity
    std::size_t slabs = 0, particles = 0;
};

/// numerics.viscous_integration = "implicit": the solves of the run (since it last started).
struct ViscousSolveSummary {
    std::uint64_t solves = 0, unconverged = 0;  // unconverged: stopped at viscous_max_iterations
    double iterations_per_solve = 0;
};

/// The step of a run's largest density deviation (RunSummary::max_density_deviation).
struct DensityExtreme {
    double t_s = 0;
    double deviation = 0;  // rho/rho0 - 1 of the particle: > 0 compressed, < 0 expanded (in tension)
    std::array<double, 3> where{0, 0, 0};  // its position [m, map coordinates on terrain]
};

struct RunSummary {
    // the run
    std::string case_name, case_file;
    std::string program;                 // "debrisflow 0.x (commit ...)": what wrote the results
    std::vector<std::string> model;      // the model as run: "material.mu = 97", ... (the checkpoint's physics fingerprint)
    std::vector<std::string> overrides;  // --set table.key=value given to the run
    std::string inputs;                  // the case's inputs fingerprint (CaseDefinition::inputs_fingerprint; "" before 2026-12-25)
    std::string status;  // "completed", "interrupted", "unstable"
    std::optional<std::string> error;
    std::size_t fluid_particles = 0, boundary_particles = 0;
    double dp_m = 0, smoothing_length_m = 0, sound_speed_ms = 0;
    std::size_t steps = 0;
    double simulated_time_s = 0, wall_time_s = 0;
    int threads = 0;
    double mass_start_kg = 0, mass_end_kg = 0;
    double peak_rss_bytes = 0;        // of the run's process
    std::vector<std::string> bodies;  // by body id
    std::optional<double> release_volume_m3;  // the fluid volume released (terrain: realised, every surge)
    std::optional<double> outflow_mass_kg;    // open domains: removed where it left the domain's box
    // terrain runs: debris beyond the area of interest's edge at the end, not yet removed (it
    // falls off the terrain's edge and is removed below the box); with the outflow, what left the area
    std::optional<double> outside_area_kg;
    std::vector<SurgeSummary> surges;         // terrain cases with [[surge]]: every release, in start order
    std::vector<InflowSummary> inflows;       // terrain cases with [[inflow]]
    std::optional<double> injected_mass_kg;   // fluid added during the run (surges, inflows)
    std::optional<TerrainSummary> terrain;
    std::vector<std::string> warnings;
    std::string end_reason;           // "end_time", "at_rest", "interrupted", "unstable"
    bool at_rest = false;             // the debris was at rest at the end (RestRule)
    std::optional<double> rest_since_s;  // when it came to rest
    double max_mach = 0, max_density_deviation = 0;  // over the run
    // the largest over the run of each step's 99th percentile of |rho/rho0 - 1| (absent in summaries
    // written before 2026-12-24), and from when it is counted where not from the start (a run resumed
    // from a checkpoint that did not keep it)
    std::optional<double> max_density_deviation_p99, density_deviation_p99_since_s;
    std::optional<DensityExtreme> largest_density_deviation;  // when and where max_density_deviation was
    std::optional<ViscousSolveSummary> viscous_solves;  // the implicit viscous solve's, when on
    // the monitors (absent in an interrupted run)
    std::optional<double> monitor_interval_s;
    std::vector<SectionSummary> sections;
    std::vector<StructureSummary> structures;
    std::optional<double> max_front_velocity_ms, front_position_m, runout_m, front_quantile, mass_error;
    std::vector<MapPoint> flow_path;
    std::vector<std::pair<std::string, std::vector<MapPoint>>> section_lines;
    // the maps (terrain cases)
    std::optional<MapsSummary> maps;
    std::optional<double> inundated_area_m2;
    std::optional<IntensityAreas> intensity_area;
    std::optional<double> deposit_volume_m3, max_deposit_depth_m;
    std::optional<ProtectedZoneSummary> protected_zone;

    const StructureSummary* structure(const std::string& name) const;
    /// The structures the flow pushed on (a peak force above zero), in summary order.
    std::vector<std::string> loaded_structures() const;
};

void to_json(nlohmann::json& j, const RunSummary& s);
void from_json(const nlohmann::json& j, RunSummary& s);

/// summary.json of a run folder, written atomically.
void write_run_summary(const std::string& path, const RunSummary& s);
/// Throws std::runtime_error naming the file if it is missing or not a run summary.
RunSummary read_run_summary(const std::string& path);

}  // namespace debrisflow

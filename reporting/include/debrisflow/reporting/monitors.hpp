#pragma once
// Monitors computed during a run (docs/case-file.md "Monitors and maps"):
//  - cross sections: discharge Q(t) from the particle volume (m / rho0) whose path crosses the
//    section line within its vertical extent, signed (positive down the flow path); the flow
//    depth and mean velocity across it from the fluid in a band 2 dp wide along the line;
//  - structures: force vector on each solid body, its component along the face normal
//    (the direction the debris pushes), the wetted face area and the mean pressure
//    F_n / wetted area, pressure at points on the face; all averaged over each sampling
//    interval (this filters the acoustic ringing of weakly compressible SPH);
//  - flow front: position along a flow path (a quantile of the particles' path coordinate),
//    front velocity, run-out;
//  - mass and energy balance;
//  - maps (terrain cases, FlowMaps) and, at the end, the volume retained by each structure.
#include <array>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>


#include "debrisflow/core/solver.hpp"
#include "debrisflow/reporting/monitor_spec.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "debrisflow/structures/scene.hpp"
#include "debrisflow/reporting/flow_maps.hpp"
#include "debrisflow/reporting/hydrograph.hpp"

namespace debrisflow {

/// Fewest particles through the flow depth at a section for its figures to be resolved.
inline constexpr int kMinFlowLayers = 4;

/// A table of samples: one row per time, named columns (first column: time_s).
struct Series {
    std::string name;
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
    std::vector<double> column(std::size_t k) const;
    std::vector<double> column(const std::string& name) const;
};

/// +1 / -1 when the step from a to b crosses segment (p, q) towards / against `normal`
/// (a unit vector across the segment), 0 when it does not cross. z of the crossing in
/// [z_min, z_max] is checked by the caller.
int segment_crossing(const Point2& a, const Point2& b, const Point2& p, const Point2& q, const Point2& normal,
                     double* fraction = nullptr);

/// What the monitors of a run need to know about the case.
struct MonitorContext {
    SolverConfig solver;
    MonitorSpec spec;
    double output_interval = 0.1;  // snapshot interval [s] (the default sampling interval follows it)
    double end_time = 1.0;         // [s]
    std::vector<std::string> body_names;  // by body id
    std::shared_ptr<const TerrainScene> terrain;  // terrain cases only
};

class RunMonitors {
public:
    RunMonitors(MonitorContext context, const ParticleSet& initial);
    ~RunMonitors();

    /// After every solver step: section crossings and the body-force integral.
    void after_step(const Solver& s);
    /// Is a sample due at the solver's time?
    bool due(double t) const { return t >= next_sample_ - 1e-12; }
    /// Fluid added during the run (Solver::add_fluid): its particles' positions for the
    /// crossings and their energy into the budget, at once.
    void added(const ParticleSet& fluid);
    /// Records one row of every series and one map sample.
    void sample(const Solver& s);
    /// Final values (hydrograph figures, loads, retained volumes, front, balance, map figures)
    /// into the summary (the files are written by write_monitor_files(), run_files.hpp).
    void finish(const Solver& s, RunSummary& summary);

    /// Monitor state for resuming (stored inside each checkpoint, so the two always match).
    std::string save() const;
    /// Throws std::runtime_error if the state does not fit this case (other sections, bodies, maps).
    void load(const std::string& state);

    double interval() const { return interval_; }
    const std::vector<Series>& series() const { return series_; }
    const FlowMaps* maps() const { return maps_.get(); }
    /// The maps by file name (map_files() order); empty without maps.
    std::vector<std::pair<std::string, Raster>> map_rasters() const;

    struct Section;

private:
    struct Body;
    struct PressurePoint;
    /// Per section, of the fluid in its band: volume, mean velocity across the line, largest
    /// depth, effective width (sized once, reused every step).
    struct BandFlow {
        std::vector<double> volume, velocity, depth, width;
    };
    /// The band figures at the solver's current step, computed once per step (they also raise
    /// each section's largest depth).
    const BandFlow& band_flow(const Solver& s);
    void record_sections(const Solver& s, double t, double dt);
    void record_structures(const Solver& s, double dt);
    void record_front(const Solver& s, double t);
    void record_balance(const Solver& s, double t);
    std::map<std::string, double> retained(const Solver& s) const;
    // (warnings: a filtered peak the run's end cut short, cut_warning())
    std::optional<DesignLoadSummary> design_load(const Body& b, std::vector<std::string>& warnings) const;
    PressurePointSummary pressure_point_summary(const PressurePoint& p, std::vector<std::string>& warnings) const;
    std::vector<double> path_coordinates(const ParticleSet& ps) const;

    MonitorContext case_;
    LocalFrame origin_;
    double interval_ = 0.1, next_sample_ = 0.0, last_sample_ = 0.0;
    double volume_per_mass_ = 0.0;  // 1 / rho0
    std::vector<Section> sections_;
    BandFlow band_;
    std::size_t band_step_ = SIZE_MAX;  // the solver step band_ is of
    std::vector<Body> bodies_;
    std::vector<PressurePoint> points_;
    Polyline path_;  // local coordinates
    // per fluid particle (by id - id_base_): previous position (local), for the crossings
    std::uint32_t id_base_ = 0;
    std::vector<std::array<Real, 3>> prev_;
    std::vector<std::uint8_t> seen_;
    std::vector<Series> series_;  // sections, structures, front, balance
    std::unique_ptr<FlowMaps> maps_;
    double energy0_ = 0.0, front0_ = 0.0, last_front_ = 0.0, max_front_speed_ = 0.0;
    bool have_front_ = false;
};

}  // namespace debrisflow

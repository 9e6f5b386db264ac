#include "debrisflow/scenarios/fluid_sources.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace debrisflow {

namespace {

// A place counts as occupied when fluid lies within this many dp of it. Less than the spacing,
// so the slab before (a spacing downstream, or 0.77 dp away across a lattice diagonal for an
// inlet at 45 degrees) leaves the places free; enough that no slab particle is put closer than
// 0.7 dp to fluid already there (inside a slow flow that backs up to the inlet, the free places
// are then above it: the stream rises, as a forced discharge would).
constexpr double kOccupiedRadius = 0.7;

// What lies around each of `places` (local coordinates): whether fluid of `ps` is within r, and
// the sum and count of the velocities of the fluid within `reach` (>= r).
struct Around {
    std::vector<char> occupied;
    std::vector<std::array<double, 3>> v_sum;
    std::vector<std::size_t> count;
};
Around around(const std::vector<std::array<double, 3>>& places, const ParticleSet& ps, double r, double reach) {
    Around out{std::vector<char>(places.size(), 0), std::vector<std::array<double, 3>>(places.size(), {0.0, 0.0, 0.0}),
               std::vector<std::size_t>(places.size(), 0)};
    if (places.empty()) return out;
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::numeric_limits<double>::max();
        hi[a] = std::numeric_limits<double>::lowest();
    }
    for (const auto& p : places)
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
        }
    const double r2 = r * r, reach2 = reach * reach;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid) continue;
        const double x[3] = {ps.x[i], ps.y[i], ps.z[i]};
        if (x[0] < lo[0] - reach || x[0] > hi[0] + reach || x[1] < lo[1] - reach || x[1] > hi[1] + reach ||
            x[2] < lo[2] - reach || x[2] > hi[2] + reach)
            continue;
        for (std::size_t p = 0; p < places.size(); ++p) {
            const double dx = x[0] - places[p][0], dy = x[1] - places[p][1], dz = x[2] - places[p][2];
            const double d2 = dx * dx + dy * dy + dz * dz;
            if (d2 >= reach2) continue;
            if (d2 < r2) out.occupied[p] = 1;
            out.v_sum[p][0] += ps.vx[i];
            out.v_sum[p][1] += ps.vy[i];
            out.v_sum[p][2] += ps.vz[i];
            ++out.count[p];
        }
    }
    return out;
}

}  // namespace

FluidSources::FluidSources(const CaseDefinition& c) : c_(c) {
    if (!c.terrain) return;
    n_surges_ = c.terrain->surges.size();
    n_inflows_ = c.terrain->inflows.size();
    surge_started_.assign(n_surges_, 0);
    inflow_.assign(n_inflows_, {});
    particle_volume_ = c.solver.dp * c.solver.dp * c.solver.dp;
    for (std::size_t i = 0; i < n_inflows_; ++i) {
        std::vector<std::array<double, 3>> p;
        for (std::size_t k = 0; k < c.terrain->inflows[i].slots.size(); ++k) p.push_back(inflow_place(c, i, k));
        places_.push_back(std::move(p));
    }
}

void FluidSources::resume(double t, const std::vector<double>& counters, const std::string& where) {
    for (std::size_t k = 0; k < n_surges_; ++k) surge_started_[k] = c_.terrain->surges[k].start_s <= t + 1e-12 ? 1 : 0;
    if (counters.size() != 2 * n_inflows_)
        throw std::runtime_error(where + ": the checkpoint's inflows do not fit this case: run without --resume");
    for (std::size_t i = 0; i < n_inflows_; ++i)
        inflow_[i] = {static_cast<std::size_t>(counters[2 * i]), static_cast<std::size_t>(counters[2 * i + 1])};
}

std::size_t FluidSources::added_particles() const {
    std::size_t n = 0;
    for (std::size_t k = 0; k < n_surges_; ++k)
        if (surge_started_[k]) n += c_.terrain->surges[k].plan.particles;
    for (const InflowState& st : inflow_) n += st.particles;
    return n;
}

std::vector<Solver::InletHold> FluidSources::inlet_holds() const {
    std::vector<Solver::InletHold> holds;
    for (std::size_t i = 0; i < n_inflows_; ++i) {
        const Inflow& in = c_.terrain->inflows[i];
        const LocalFrame& f = c_.terrain->columns.frame;
        const auto [lo, hi] = inflow_ids(c_, i);
        const double nx = in.downstream[0], ny = in.downstream[1];
        holds.push_back({lo, hi, {nx, ny, 0.0}, nx * (in.line.front().x - f.ox) + ny * (in.line.front().y - f.oy), in.velocity_ms});
    }
    return holds;
}

void FluidSources::after_step(double t, const ParticleSet& now, const Add& add, std::vector<std::string>& warnings,
                              std::ostream* progress) {
    start_surges(t, now, add, warnings, progress);
    feed_inflows(t, now, add);
}

// Further surges start after the step that reaches their start time (so a checkpoint at t
// holds exactly those with start <= t).
void FluidSources::start_surges(double t, const ParticleSet& now, const Add& add, std::vector<std::string>& warnings,
                                std::ostream* progress) {
    for (std::size_t k = 0; k < n_surges_; ++k) {
        const Surge& sg = c_.terrain->surges[k];
        if (surge_started_[k] || t < sg.start_s - 1e-12) continue;
        const ParticleSet fluid = build_surge_particles(c_, k);
        std::vector<std::array<double, 3>> at(fluid.size());
        for (std::size_t p = 0; p < fluid.size(); ++p) at[p] = {fluid.x[p], fluid.y[p], fluid.z[p]};
        const auto hit = around(at, now, 0.5 * c_.solver.dp, 0.5 * c_.solver.dp).occupied;
        if (const auto n = static_cast<std::size_t>(std::count(hit.begin(), hit.end(), 1)); n > 0) {
            std::ostringstream w;
            w << "surge '" << sg.name << "': " << n << " of its " << fluid.size() << " particles started within dp/2 of debris "
              << "already there (at t = " << t << " s): place surges where the flow has left";
            warnings.push_back(w.str());
            if (progress) *progress << "warning: " << w.str() << "\n";
        }
        add(fluid);
        surge_started_[k] = 1;
        if (progress)
            *progress << "  t = " << t << " s: surge '" << sg.name << "' starts (" << sg.plan.particles << " particles, "
                      << sg.plan.realised_volume_m3 << " m3)\n";
    }
}

// Inflows: a slab every dp / u with the volume the hydrograph delivered since the last (to one
// particle), in the lowest free places of the band; what finds no free place waits for the next.
void FluidSources::feed_inflows(double t, const ParticleSet& now, const Add& add) {
    for (std::size_t i = 0; i < n_inflows_; ++i) {
        const Inflow& in = c_.terrain->inflows[i];
        InflowState& st = inflow_[i];
        const double interval = in.slab_interval_s(c_.solver.dp), t0 = in.hydrograph.front()[0];
        if (t < t0 + static_cast<double>(st.slabs + 1) * interval - 1e-12) continue;
        const double due = std::floor(in.volume_until(t) / particle_volume_ + 0.5);
        const std::size_t target = std::min(in.max_particles, static_cast<std::size_t>(std::max(0.0, due)));
        if (target <= st.particles) {
            ++st.slabs;  // this slab's time has come (at most one a step) and nothing is due
            continue;
        }
        // at least the places of the band's two lowest layers (a film one particle thick is
        // not resolved and sticks to the inlet), except for the hydrograph's last particles:
        // short of that, the slab keeps its time and waits for the next step (so what is due
        // lags what entered by less than one slab)
        const std::size_t least = std::min(in.min_slab, in.max_particles - 1 - std::min(st.particles, in.max_particles - 1));
        if (target - st.particles < least) continue;
        ++st.slabs;  // this slab's time has come (at most one a step)
        const Around a = around(places_[i], now, kOccupiedRadius * c_.solver.dp, 2.0 * c_.solver.h());
        std::vector<std::size_t> free;
        for (std::size_t p = 0; p < places_[i].size() && free.size() < target - st.particles; ++p)
            if (!a.occupied[p]) free.push_back(p);
        if (free.empty()) continue;  // the volume waits for the next slab
        ParticleSet slab = build_inflow_slab(c_, i, st.particles, free);
        add(slab);
        st.particles += free.size();
    }
}

bool FluidSources::pending(double end_t) const {
    for (std::size_t k = 0; k < n_surges_; ++k)
        if (!surge_started_[k] && c_.terrain->surges[k].start_s < end_t) return true;
    for (std::size_t i = 0; i < n_inflows_; ++i) {
        const Inflow& in = c_.terrain->inflows[i];
        const double due = std::floor(in.volume_until(end_t) / particle_volume_ + 0.5);
        if (static_cast<double>(inflow_[i].particles) + 1 < std::min(due, static_cast<double>(in.max_particles))) return true;
    }
    return false;
}

std::vector<double> FluidSources::save() const {
    std::vector<double> k;
    for (const InflowState& st : inflow_) {
        k.push_back(static_cast<double>(st.slabs));
        k.push_back(static_cast<double>(st.particles));
    }
    return k;
}

void FluidSources::summarise(double t, RunSummary& sum) const {
    if (!c_.terrain) return;
    const TerrainScene& ts = *c_.terrain;
    if (n_surges_ > 0) {
        if (!ts.release.area.empty() || ts.release.depth_raster)  // [release] may be left out
            sum.surges.push_back({"release", 0.0, ts.plan.particles, ts.plan.requested_volume_m3, ts.plan.realised_volume_m3, true});
        for (std::size_t k = 0; k < n_surges_; ++k) {
            const Surge& sg = ts.surges[k];
            sum.surges.push_back({sg.name, sg.start_s, sg.plan.particles, sg.plan.requested_volume_m3,
                                  sg.plan.realised_volume_m3, surge_started_[k] != 0});
            if (surge_started_[k]) *sum.release_volume_m3 += sg.plan.realised_volume_m3;  // released within the run
        }
    }
    for (std::size_t i = 0; i < n_inflows_; ++i) {
        const Inflow& in = ts.inflows[i];
        InflowSummary g;
        g.name = in.name;
        g.hydrograph_volume_m3 = in.volume();
        g.due_volume_m3 = in.volume_until(t);
        g.slabs = inflow_[i].slabs;
        g.particles = inflow_[i].particles;
        g.injected_volume_m3 = static_cast<double>(inflow_[i].particles) * particle_volume_;
        g.peak_discharge_m3s = in.peak();
        g.velocity_ms = in.velocity_ms;
        *sum.release_volume_m3 += g.injected_volume_m3;
        const double slab_volume = in.peak() * in.slab_interval_s(c_.solver.dp);  // at the peak
        if (g.due_volume_m3 - g.injected_volume_m3 > std::max(slab_volume, particle_volume_) * (1 + 1e-9)) {
            std::ostringstream w;
            w.precision(4);
            w << "inflow '" << in.name << "': " << g.injected_volume_m3 << " m3 entered of the " << g.due_volume_m3
              << " m3 its hydrograph holds by t = " << t
              << " s: the inlet band was full of slower flow (the stream backed up to the inlet); give a larger velocity or "
                 "a wider inlet";
            sum.warnings.push_back(w.str());
        }
        sum.inflows.push_back(g);
    }
}

}  // namespace debrisflow

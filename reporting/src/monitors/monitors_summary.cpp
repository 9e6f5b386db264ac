// What a run reports from its monitors: the volumes the structures retain, the pressure
// points' and dams' design figures, the run summary (finish()) and the flow-map rasters.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "debrisflow/reporting/monitors.hpp"
#include "debrisflow/reporting/run_files.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "monitors_parts.hpp"

namespace debrisflow {

std::map<std::string, double> RunMonitors::retained(const Solver& s) const {
    std::map<std::string, double> out;
    if (!case_.terrain) return out;
    const TerrainScene& t = *case_.terrain;
    const ParticleSet& ps = s.particles();
    for (const auto& b : t.built) {
        double v = 0;
        const CheckDam* dam = nullptr;
        for (const auto& d : t.structures.dams)
            if (d.name == b.name) dam = &d;
        // a dam's storage space: upstream of its crest chord a-e, within its span, where the
        // ground lies below the crest
        const Point2 a = dam ? dam->crest.front() : Point2{0, 0}, e = dam ? dam->crest.back() : Point2{1, 0};
        const double L = std::hypot(e.x - a.x, e.y - a.y);
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (ps.kind[i] != Kind::Fluid) continue;
            const Point2 p{ps.x[i] + origin_.ox, ps.y[i] + origin_.oy};
            bool in = false;
            if (dam) {
                const double along = ((p.x - a.x) * (e.x - a.x) + (p.y - a.y) * (e.y - a.y)) / (L * L);
                const double off = (p.x - a.x) * b.downstream[0] + (p.y - a.y) * b.downstream[1];
                const auto g = t.edited.sample(p.x, p.y);
                in = along >= 0 && along <= 1 && off < 0 && g.ok && g.value < b.crest_elevation;
            } else {
                in = b.footprint.contains(p.x, p.y);
            }
            if (in) v += ps.mass[i] * volume_per_mass_;
        }
        out[b.name] = v;
    }
    return out;
}

namespace {
// A filtered peak that the run's end cut short (filtered_peak(): the largest raw value within
// half a window of the end): the figure is a shorter window's, and the event may not be over.
void cut_warning(const SeriesPeak& f, const std::string& what, double window, double end, std::vector<std::string>& warnings) {
    if (!f.cut_by_end) return;
    std::ostringstream w;
    w.precision(4);
    w << what << ": its largest value came within half the " << window << " s filter window of the end of the run (t = " << end
      << " s), so its filtered peak is over the shorter window that fits and the event may not be over; run to at least t = "
      << end + 0.5 * window << " s (output.end_time) for the full window";
    warnings.push_back(w.str());
}
}  // namespace

PressurePointSummary RunMonitors::pressure_point_summary(const PressurePoint& p, std::vector<std::string>& warnings) const {
    PressurePointSummary e;
    e.name = p.name;
    e.peak_pressure_Pa = p.peak;
    e.time_of_peak_s = p.time_of_peak;
    if (p.area <= 0) return e;
    // a sensor's reading filtered like the structure's force (the load cell's window)
    e.area_m2 = p.area;
    e.covered_area_m2 = p.covered_area;
    const Series& st = series_[1];
    const SeriesPeak f = filtered_peak(st.column(0), st.column(p.structure + "_" + p.name + "_pressure_Pa"),
                                       case_.spec.loads.filter_window_s);
    e.filtered_peak_pressure_Pa = std::max(0.0, f.value);
    e.time_of_filtered_peak_s = f.time_s;
    cut_warning(f, "pressure sensor '" + p.name + "' on '" + p.structure + "'", case_.spec.loads.filter_window_s,
                st.rows.empty() ? 0.0 : st.rows.back()[0], warnings);
    return e;
}

std::optional<DesignLoadSummary> RunMonitors::design_load(const Body& b, std::vector<std::string>& warnings) const {
    if (b.approach < 0) return std::nullopt;
    const LoadSpec& spec = case_.spec.loads;
    const Section& approach = sections_[static_cast<std::size_t>(b.approach)];
    const Series& sec = series_[0];
    const Series& st = series_[1];
    const auto h = sec.column(approach.name + "_flow_depth_m"), v = sec.column(approach.name + "_velocity_ms"),
               w = sec.column(approach.name + "_width_m");
    // the approaching flow at the sample of its largest momentum flux v |v| h w towards the
    // structure (not the peak discharge: an interval's discharge and an instant's depth differ
    // while the front crosses the band; not the largest depth: that is the deposit's, later)
    std::size_t at = 0;
    double best = 0;
    for (std::size_t r = 0; r < h.size(); ++r)
        if (v[r] * std::abs(v[r]) * h[r] * w[r] > best) {
            best = v[r] * std::abs(v[r]) * h[r] * w[r];
            at = r;
        }
    if (!(best > 0)) return std::nullopt;  // no flow reached it
    if (at + 1 == sec.rows.size() && sec.rows.size() > 1) {  // it may still be rising: the figures depend on when the run ends
        std::ostringstream w;
        w.precision(4);
        w << "check dam '" << b.name << "': the flow approaching it was largest at the run's last sample (t = " << sec.rows[at][0]
          << " s), so its approach depth and velocity, and the formulas' loads, are the end's and may still be rising; run longer "
             "(output.end_time) until the approach flow has passed its peak";
        warnings.push_back(w.str());
    }
    DesignLoadSummary d;
    d.approach_section = approach.name;
    d.approach_distance_m = b.approach_distance;
    d.approach_time_s = sec.rows[at][0];
    d.approach = {h[at], v[at], w[at]};
    // the face-normal force filtered like a load cell
    const SeriesPeak f = filtered_peak(st.column(0), st.column(b.name + "_Fn_N"), spec.filter_window_s);
    d.filter_window_s = spec.filter_window_s;
    d.filtered_peak_force_N = std::max(0.0, f.value);
    d.time_of_filtered_peak_s = f.time_s;
    cut_warning(f, "check dam '" + b.name + "', the force on its face", spec.filter_window_s, st.rows.empty() ? 0.0 : st.rows.back()[0],
                warnings);
    const double face = d.approach.depth_m * d.approach.width_m;
    d.face_pressure_Pa = face > 0 ? d.filtered_peak_force_N / face : 0.0;
    for (const FormulaLoad& l : design_formulas(d.approach, case_.solver.rho0, spec))
        d.formulas.push_back({l, l.force_N > 0 ? d.filtered_peak_force_N / l.force_N : 0.0});
    return d;
}

void RunMonitors::finish(const Solver& s, RunSummary& out) {
    if (s.time() > last_sample_ + 1e-12 || series_[0].rows.empty()) sample(s);
    out.monitor_interval_s = interval_;
    // sections
    out.sections.clear();
    const auto times = series_[0].column(0);
    for (std::size_t k = 0; k < sections_.size(); ++k) {
        if (sections_[k].approach) continue;  // a dam's approach: in its design figures
        const auto q = series_[0].column(k + 1);
        const HydrographStats h = hydrograph_stats(times, q, times.empty() ? 0.0 : times.front(), sections_[k].threshold);
        SectionSummary e;
        e.name = sections_[k].name;
        e.peak_discharge_m3s = h.peak_m3s;
        e.time_of_peak_s = h.time_of_peak_s;
        e.volume_m3 = sections_[k].total_volume;
        e.threshold_m3s = h.threshold_m3s;
        if (h.arrival_s >= 0) e.arrival_time_s = h.arrival_s;
        if (case_.spec.discharge_window_s > 0 && !q.empty()) {
            const SeriesPeak f = filtered_peak(times, q, case_.spec.discharge_window_s);
            e.filtered_peak_discharge_m3s = std::max(0.0, f.value);
            if (f.value > 0) e.time_of_filtered_peak_s = f.time_s;  // (no flow: no time)
            e.discharge_window_s = case_.spec.discharge_window_s;
            cut_warning(f, "section '" + e.name + "', the discharge", case_.spec.discharge_window_s, times.back(), out.warnings);
        }
        e.max_flow_depth_m = sections_[k].max_depth;  // of every step, not only the samples
        for (double v : series_[0].column(e.name + "_velocity_ms")) e.max_velocity_ms = std::max(e.max_velocity_ms, v);
        out.sections.push_back(e);
        // a section's figures need the flow resolved through its depth (docs/verification.md:
        // at 1-2 particles the flow runs nearly without friction)
        const double dp = case_.solver.dp;
        if (e.volume_m3 > 0 && e.max_flow_depth_m / dp < kMinFlowLayers - 1e-6) {
            std::ostringstream w;
            w.precision(3);
            w << "section '" << e.name << "': the flow through it was at most " << e.max_flow_depth_m / dp << " particles deep ("
              << e.max_flow_depth_m << " m at dp = " << dp << " m; fewer than " << kMinFlowLayers
              << "): its discharge, and the loads of that flow, are not resolved; refine dp";
            out.warnings.push_back(w.str());
        }
    }
    // structures
    const std::map<std::string, double> kept = retained(s);
    auto kept_of = [&](const std::string& name) {
        const auto it = kept.find(name);
        return it == kept.end() ? std::optional<double>() : std::optional<double>(it->second);
    };
    out.structures.clear();
    for (const Body& b : bodies_) {
        StructureSummary e;
        e.name = b.name;
        e.type = b.type;
        e.peak_force_N = b.peak_force;
        e.peak_pressure_Pa = b.peak_pressure;
        e.time_of_peak_s = b.time_of_peak;
        e.time_of_peak_pressure_s = b.time_of_peak_pressure;
        e.face_area_m2 = b.face_area;
        e.retained_volume_m3 = kept_of(b.name);
        for (const auto& p : points_)
            if (p.structure == b.name) e.pressure_points.push_back(pressure_point_summary(p, out.warnings));
        e.design = design_load(b, out.warnings);
        // the design figures rest on the approaching flow: resolved through its depth as a
        // section's must be
        const double dp = case_.solver.dp;
        if (e.design && e.design->approach.depth_m / dp < kMinFlowLayers - 1e-6) {
            std::ostringstream w;
            w.precision(3);
            w << "check dam '" << b.name << "': its design figures rest on an approach flow " << e.design->approach.depth_m / dp
              << " particles deep (" << e.design->approach.depth_m << " m at dp = " << dp << " m, section '"
              << e.design->approach_section << "'; fewer than " << kMinFlowLayers
              << "): the approach depth, velocity and the formulas' loads are not resolved; refine dp";
            out.warnings.push_back(w.str());
        }
        out.structures.push_back(e);
    }
    for (const PressurePoint& p : points_)  // a point that never read a pressure is not on the wetted face
        if (!(p.peak > 0)) {
            std::ostringstream w;
            w.precision(3);
            w << "pressure point '" << p.name << "' on '" << p.structure << "' read no pressure in the whole run: it is not on "
              << "the face the flow wetted (inside the structure's built body, which is wider at a coarse dp, behind it, "
              << "or where the flow did not reach); move it onto the upstream face";
            out.warnings.push_back(w.str());
        }
    for (const PressurePoint& p : points_)  // a sensor needs a few particles to average over
        if (p.area > 0 && p.plate.size() < 4) {
            std::ostringstream w;
            w.precision(3);
            w << "pressure sensor '" << p.name << "' on '" << p.structure << "': its " << p.area << " m2 cover "
              << p.plate.size() << " face particle(s) at dp = " << case_.solver.dp << " m (" << p.covered_area
              << " m2): its reading is a particle's pressure, not the mean over the sensor; refine dp or enlarge the area";
            out.warnings.push_back(w.str());
        } else if (p.area > 0 && p.covered_area < 0.5 * p.area) {  // the rest of it is off the face
            std::ostringstream w;
            w.precision(3);
            w << "pressure sensor '" << p.name << "' on '" << p.structure << "': its face particles cover " << p.covered_area
              << " of its " << p.area << " m2: the rest reaches off the face (above the crest, into the ground or past the "
              << "banks), and its reading is the mean over the part on the face; move it or make it smaller";
            out.warnings.push_back(w.str());
        }
    if (case_.terrain)  // platforms (no body): retained volume only
        for (const auto& b : case_.terrain->built)
            if (b.body < 0) {
                StructureSummary e;
                e.name = b.name;
                e.type = b.type;
                e.retained_volume_m3 = kept_of(b.name);
                out.structures.push_back(e);
            }
    if (maps_ && case_.terrain)  // mean deposit thickness over each platform and basin
        for (auto& e : out.structures)
            for (const auto& b : case_.terrain->built)
                if (b.name == e.name && b.type != "check_dam") {
                    const Raster& h = maps_->depth();
                    double sum = 0;
                    int n = 0;
                    for (int r = 0; r < h.ny; ++r)
                        for (int cc = 0; cc < h.nx; ++cc)
                            if (std::isfinite(h.at(cc, r)) && b.footprint.contains(h.centre_x(cc), h.centre_y(r))) {
                                sum += h.at(cc, r);
                                ++n;
                            }
                    e.mean_deposit_depth_m = n ? sum / n : 0.0;
                }
    // front and balance
    out.max_front_velocity_ms = max_front_speed_;
    out.front_position_m = last_front_;
    out.runout_m = last_front_ - front0_;
    out.front_quantile = case_.spec.front_quantile;
    out.mass_error = series_[3].rows.empty() ? 0.0 : series_[3].rows.back()[3];
    out.flow_path.clear();
    for (const auto& p : path_) out.flow_path.push_back({p.x + origin_.ox, p.y + origin_.oy});
    out.section_lines.clear();
    for (const auto& sec : case_.spec.sections) {
        std::vector<MapPoint> l;
        for (const auto& p : sec.line) l.push_back({p.x, p.y});
        out.section_lines.emplace_back(sec.name, l);
    }
    if (maps_) {
        const FlowMaps& m = *maps_;
        MapsSummary ms;
        for (const auto& f : map_files()) ms.files[f.name] = map_file_path(f.name);
        ms.files["inundation_polygons"] = std::string(kInundationPolygons);
        ms.crs = crs_label(m.depth().crs_wkt);
        ms.cell_m = m.depth().dx;
        ms.inundation_depth_m = m.spec().inundation_depth_m;
        out.maps = ms;
        out.inundated_area_m2 = m.inundated_area_m2();
        if (m.lone_particle_depth_m() > ms.inundation_depth_m) {
            std::ostringstream w;
            w.precision(3);
            w << "one particle alone makes up to " << m.lone_particle_depth_m() << " m of depth on the maps (dp = " << case_.solver.dp
              << " m spread over a radius of " << m.smoothing_radius_m() << " m), more than the inundation depth "
              << ms.inundation_depth_m << " m: isolated particles count as inundated, so the inundated areas and "
                 "intensity areas hold single-particle splash; refine dp or raise maps.inundation_depth";
            out.warnings.push_back(w.str());
        }
        const auto ia = m.intensity_area_m2();
        out.intensity_area = IntensityAreas{ia[1], ia[2], ia[3]};
        out.deposit_volume_m3 = m.deposit_volume_m3();
        out.max_deposit_depth_m = m.max_deposit_depth_m();
        if (case_.spec.protected_zone) {
            ProtectedZoneSummary z;
            z.name = case_.spec.protected_zone_name;
            z.inundated_area_m2 = m.inundated_area_m2(&*case_.spec.protected_zone);
            for (const auto& p : case_.spec.protected_zone->outer) z.polygon.push_back({p.x, p.y});
            out.protected_zone = z;
        }
    }
}

std::vector<std::pair<std::string, Raster>> RunMonitors::map_rasters() const {
    if (!maps_) return {};
    const FlowMaps& m = *maps_;
    return {{"deposit_depth", m.depth()},       {"max_depth", m.max_depth()},   {"max_velocity", m.max_velocity()},
            {"max_pressure", m.max_pressure()}, {"max_vh", m.max_vh()},         {"arrival_time", m.arrival()},
            {"inundation", m.inundation()},     {"intensity", m.intensity()}};
}

}  // namespace debrisflow

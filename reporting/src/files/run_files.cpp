#include "debrisflow/reporting/run_files.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/reporting/results_hdf5.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "debrisflow/terrain/qgis_style.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "debrisflow/terrain/vector_io.hpp"

namespace debrisflow {

namespace fs = std::filesystem;

std::string series_file(const std::string& series_name) { return series_name + ".csv"; }

const std::vector<MapFile>& map_files() {
    // class colours after the Swiss hazard maps (BUWAL 1997): high red, medium blue, low yellow
    static const std::vector<MapFile> files = {
        {"deposit_depth", "final deposit depth [m]", "m", {}, false},
        {"max_depth", "maximum flow depth [m]", "m", {}, false},
        {"max_velocity", "maximum flow velocity [m/s] (nodata: never reached)", "m/s", {}, true},
        {"max_pressure", "maximum impact pressure rho v^2 [Pa] (nodata: never reached)", "Pa", {}, true},
        {"max_vh", "maximum v h [m2/s] (nodata: never reached)", "m2/s", {}, true},
        {"arrival_time", "arrival time [s] (nodata: never inundated)", "s", {}, false},
        {"inundation", "inundated (max depth above the threshold): 1; nodata: not", "", {{{30, 120, 220}}}, false, {"inundated"}},
        {"intensity", "intensity class: 1 low, 2 medium, 3 high; nodata: none",
         "", {{{255, 230, 0}}, {{0, 90, 255}}, {{230, 0, 0}}}, false, {"low", "medium", "high"}}};
    return files;
}

std::string map_file_path(const std::string& name) { return "maps/" + name + ".tif"; }

const MapFile* map_file(const std::string& name) {
    const auto& files = map_files();
    const auto f = std::find_if(files.begin(), files.end(), [&](const MapFile& m) { return m.name == name; });
    return f != files.end() ? &*f : nullptr;
}

namespace {

const Rgb8 kInundationBlue{30, 120, 220};

}  // namespace

void write_results_geopackage(const std::string& path, const RunMonitors& monitors, const RunSummary& sum,
                              const std::vector<std::pair<std::string, Polygon>>& footprints) {
    const FlowMaps& m = *monitors.maps();
    std::vector<VectorLayer> layers;
    VectorLayer inundation = region_layer(m.inundation(), m.max_depth(), m.min_polygon_area_m2(), "inundation").first;
    inundation.qml = polygon_qml(kInundationBlue, 0.5);
    layers.push_back(inundation);
    VectorLayer structures{"structures", false, {}, polygon_qml({120, 120, 120}, 0.9)};
    for (const auto& [name, footprint] : footprints) {
        const StructureSummary* st = sum.structure(name);
        VectorFeature f{{footprint}, {}, {{"name", name}, {"type", st ? st->type : std::string()}}, {}};
        const bool design = st && st->design;
        f.numbers = {{"peak_force_kN", st ? kilo(st->peak_force_N) : std::nullopt},
                     {"filtered_peak_force_kN", design ? kilo(st->design->filtered_peak_force_N) : std::nullopt},
                     {"face_pressure_kPa", design ? kilo(st->design->face_pressure_Pa) : std::nullopt},
                     {"time_of_peak_s", st ? st->time_of_peak_s : std::nullopt},
                     {"retained_volume_m3", st ? st->retained_volume_m3 : std::nullopt},
                     {"mean_deposit_depth_m", st ? st->mean_deposit_depth_m : std::nullopt}};
        structures.features.push_back(f);
    }
    layers.push_back(structures);
    VectorLayer sections{"sections", true, {}, line_qml({200, 0, 120}, 0.8)};
    for (const auto& [name, line] : sum.section_lines) {
        const auto s = std::find_if(sum.sections.begin(), sum.sections.end(), [&](const SectionSummary& x) { return x.name == name; });
        VectorFeature f{{}, {}, {{"name", name}}, {}};
        for (const MapPoint& p : line) f.line.push_back({p[0], p[1]});
        const bool found = s != sum.sections.end();
        const auto v = [&](double SectionSummary::*field) { return found ? std::optional<double>((*s).*field) : std::nullopt; };
        f.numbers = {{"Qm_m3s", v(&SectionSummary::peak_discharge_m3s)},
                     {"Qm_filtered_m3s", found ? s->filtered_peak_discharge_m3s : std::nullopt},
                     {"t0_s", found ? s->arrival_time_s : std::nullopt},
                     {"time_of_peak_s", found && s->peak_discharge_m3s > 0 ? v(&SectionSummary::time_of_peak_s) : std::nullopt},
                     {"volume_m3", v(&SectionSummary::volume_m3)},
                     {"max_flow_depth_m", v(&SectionSummary::max_flow_depth_m)},
                     {"max_velocity_ms", v(&SectionSummary::max_velocity_ms)}};
        sections.features.push_back(f);
    }
    layers.push_back(sections);
    if (sum.protected_zone && sum.protected_zone->polygon.size() >= 3) {
        Polygon p;
        for (const MapPoint& q : sum.protected_zone->polygon) p.outer.push_back({q[0], q[1]});
        layers.push_back({"protected_zone", false,
                          {{{p}, {}, {{"name", sum.protected_zone->name}}, {{"inundated_area_m2", sum.protected_zone->inundated_area_m2}}}},
                          polygon_qml({230, 0, 0}, 0.25)});
    }
    write_vector_layers(path, m.max_depth().crs_wkt, layers);
}

void write_monitor_files(const std::string& run_dir, const RunMonitors& monitors, const RunSummary& summary,
                         const std::vector<std::pair<std::string, Polygon>>& footprints) {
    const std::string summary_json = nlohmann::json(summary).dump();
    const fs::path dir(run_dir);
    for (const Series& ser : monitors.series()) {
        if (ser.columns.size() <= 1 && ser.name != "front" && ser.name != "balance") continue;
        AtomicTextFile f((dir / series_file(ser.name)).string());
        auto& o = f.stream();
        o.precision(9);
        for (std::size_t k = 0; k < ser.columns.size(); ++k) o << (k ? "," : "") << ser.columns[k];
        o << "\n";
        for (const auto& r : ser.rows) {
            for (std::size_t k = 0; k < r.size(); ++k) o << (k ? "," : "") << r[k];
            o << "\n";
        }
        f.commit();
    }
    // the maps as written, to the GeoTIFFs and run.h5 alike: those whose never-reached cells
    // are nodata (the maximum depth stayed 0) get it here once (run.h5 had 0 there)
    auto rasters = monitors.map_rasters();
    for (auto& [name, out] : rasters)
        if (const MapFile* f = map_file(name); f && f->nodata_where_dry)
            for (std::size_t k = 0; k < out.z.size(); ++k)
                if (!(monitors.maps()->max_depth().z[k] > 0)) out.z[k] = Raster::nodata();
    if (!rasters.empty()) {
        fs::create_directories(dir / "maps");
        for (const auto& [name, out] : rasters) {
            const MapFile* f = map_file(name);
            MapStyle style{f ? f->description : name, f ? f->unit : "", {}};
            if (f) style.classes = f->classes;
            const std::string path = (dir / map_file_path(name)).string();
            write_map_geotiff(path, out, style);
            write_file_atomic(qml_path(path), raster_qml(out, style, f ? f->class_labels : std::vector<std::string>{}));
        }
        const FlowMaps& m = *monitors.maps();
        const Raster inundation = m.inundation();
        for (const char* file : {kInundationPolygons, kInundationGeoPackage})
            write_region_polygons((dir / file).string(), inundation, m.max_depth(), m.min_polygon_area_m2(), "inundation");
        write_file_atomic(qml_path((dir / kInundationPolygons).string()), polygon_qml(kInundationBlue, 0.5));
        write_results_geopackage((dir / kResultsGeoPackage).string(), monitors, summary, footprints);
    }
    write_run_hdf5((dir / kHdf5File).string(), monitors.series(), rasters, summary_json);
}

}  // namespace debrisflow

#include "debrisflow/reporting/run_files.hpp"

#include <algorithm>
#include <filesystem>

#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/reporting/results_hdf5.hpp"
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
        {"inundation", "inundated (max depth above the threshold): 1; nodata: not", "", {{{30, 120, 220}}}, false},
        {"intensity", "intensity class: 1 low, 2 medium, 3 high; nodata: none",
         "", {{{255, 230, 0}}, {{0, 90, 255}}, {{230, 0, 0}}}, false}};
    return files;
}

std::string map_file_path(const std::string& name) { return "maps/" + name + ".tif"; }

void write_monitor_files(const std::string& run_dir, const RunMonitors& monitors, const std::string& summary_json) {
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
    const auto rasters = monitors.map_rasters();
    if (!rasters.empty()) {
        fs::create_directories(dir / "maps");
        for (const auto& [name, raster] : rasters) {
            const auto& files = map_files();
            const auto f = std::find_if(files.begin(), files.end(), [&](const MapFile& m) { return m.name == name; });
            MapStyle style{f != files.end() ? f->description : name, f != files.end() ? f->unit : "", {}};
            Raster out = raster;
            if (f != files.end()) {
                style.classes = f->classes;
                if (f->nodata_where_dry)  // never reached: the maximum depth stayed 0
                    for (std::size_t k = 0; k < out.z.size(); ++k)
                        if (!(monitors.maps()->max_depth().z[k] > 0)) out.z[k] = Raster::nodata();
            }
            write_map_geotiff((dir / map_file_path(name)).string(), out, style);
        }
        const FlowMaps& m = *monitors.maps();
        const Raster inundation = m.inundation();
        for (const char* file : {kInundationPolygons, kInundationGeoPackage})
            write_region_polygons((dir / file).string(), inundation, m.max_depth(), m.min_polygon_area_m2(), "inundation");
    }
    write_run_hdf5((dir / kHdf5File).string(), monitors.series(), rasters, summary_json);
}

}  // namespace debrisflow

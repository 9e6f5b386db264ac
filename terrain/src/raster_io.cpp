#include "debrisflow/terrain/raster_io.hpp"

#include "vsimem_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <gdal_utils.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "gdal_init.hpp"

namespace debrisflow {

namespace {

struct DatasetCloser {
    void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

OGRSpatialReference srs_from_wkt(const std::string& wkt) {
    OGRSpatialReference srs;
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (!wkt.empty()) srs.importFromWkt(wkt.c_str());
    return srs;
}

std::string to_wkt(const OGRSpatialReference& srs) {
    char* w = nullptr;
    srs.exportToWkt(&w);
    std::string s = w ? w : "";
    CPLFree(w);
    return s;
}

}  // namespace

std::string crs_wkt_from(const std::string& user_input, const std::string& what) {
    ensure_gdal();
    OGRSpatialReference srs;
    if (srs.SetFromUserInput(user_input.c_str()) != OGRERR_NONE)
        throw TerrainError(what + ": '" + user_input + "' is not a CRS GDAL knows (expected e.g. \"EPSG:32633\")");
    return to_wkt(srs);
}

std::string utm_crs_for(double lon, double lat) {
    int zone = static_cast<int>(std::floor((lon + 180.0) / 6.0)) + 1;
    zone = std::min(std::max(zone, 1), 60);
    return "EPSG:" + std::to_string((lat >= 0 ? 32600 : 32700) + zone);
}

std::string crs_label(const std::string& wkt) {
    ensure_gdal();
    if (wkt.empty()) return "no CRS";
    OGRSpatialReference srs = srs_from_wkt(wkt);
    const char* name = srs.GetName();
    const char* auth = srs.GetAuthorityName(nullptr);
    const char* code = srs.GetAuthorityCode(nullptr);
    std::string s;
    if (auth && code) s = std::string(auth) + ":" + code + " ";
    s += std::string("(") + (name ? name : "unnamed") + ")";
    return s;
}

bool same_crs(const std::string& a, const std::string& b) {
    ensure_gdal();
    if (a.empty() || b.empty()) return a.empty() && b.empty();
    const OGRSpatialReference sa = srs_from_wkt(a), sb = srs_from_wkt(b);
    const char* opts[] = {"IGNORE_DATA_AXIS_TO_SRS_AXIS_MAPPING=YES", "CRITERION=EQUIVALENT_EXCEPT_AXIS_ORDER_GEOGCRS",
                          nullptr};
    return sa.IsSame(&sb, opts);
}

Raster read_dem(const std::string& path, const DemReadOptions& options) {
    ensure_gdal();
    if (!std::filesystem::exists(path)) throw TerrainError(path + ": raster file not found");
    DatasetPtr src(static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr,
                                                         nullptr, nullptr)));
    if (!src) throw TerrainError(path + ": not a raster GDAL can read" + last_gdal_error());
    if (src->GetRasterCount() < 1) throw TerrainError(path + ": the raster has no band");
    {   // a truncated or damaged file can open with its header half read (no CRS, no geotransform):
        // its last row is then missing, and that is the error to report, not the missing CRS
        const int nx = src->GetRasterXSize(), ny = src->GetRasterYSize();
        std::vector<double> row(static_cast<std::size_t>(std::max(nx, 1)));
        CPLErrorReset();
        if (nx < 1 || ny < 1 ||
            src->GetRasterBand(1)->RasterIO(GF_Read, 0, ny - 1, nx, 1, row.data(), nx, 1, GDT_Float64, 0, 0) != CE_None)
            throw TerrainError(path + ": cannot read the raster's last row: the file is truncated or damaged" + last_gdal_error());
    }

    std::string wkt = src->GetProjectionRef() ? src->GetProjectionRef() : "";
    std::string target = options.target_crs.empty() ? "" : crs_wkt_from(options.target_crs, path + ": terrain.crs");
    if (wkt.empty()) {
        if (target.empty())
            throw TerrainError(path + ": the DEM has no CRS; name the one it is in with terrain.crs (e.g. \"EPSG:32633\")");
        wkt = target;  // a bare grid (e.g. an ASCII grid without .prj) is taken to be in the named CRS
        src->SetProjection(wkt.c_str());
    }
    const OGRSpatialReference srs = srs_from_wkt(wkt);
    if (target.empty() && srs.IsGeographic()) {
        double gt[6];
        src->GetGeoTransform(gt);
        const double lon = gt[0] + 0.5 * src->GetRasterXSize() * gt[1];
        const double lat = gt[3] + 0.5 * src->GetRasterYSize() * gt[5];
        target = crs_wkt_from(utm_crs_for(lon, lat), path);
    }

    DatasetPtr warped;
    GDALDataset* ds = src.get();
    if (!target.empty() && !same_crs(target, wkt)) {
        const std::string nodata_text = "-3.4e38";
        std::vector<std::string> args = {"-of", "MEM", "-r", "bilinear", "-t_srs", target, "-dstnodata", nodata_text};
        int has_nd = 0;
        src->GetRasterBand(1)->GetNoDataValue(&has_nd);
        if (!has_nd) { args.push_back("-srcnodata"); args.push_back("None"); }
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        GDALWarpAppOptions* wo = GDALWarpAppOptionsNew(argv.data(), nullptr);
        GDALDatasetH in = src.get();
        int err = 0;
        warped.reset(static_cast<GDALDataset*>(GDALWarp("", nullptr, 1, &in, wo, &err)));
        GDALWarpAppOptionsFree(wo);
        if (!warped || err) throw TerrainError(path + ": reprojection to " + crs_label(target) + " failed" + last_gdal_error());
        ds = warped.get();
        wkt = target;
    }
    const OGRSpatialReference work = srs_from_wkt(wkt);
    if (work.IsGeographic())
        throw TerrainError(path + ": the working CRS " + crs_label(wkt) + " is geographic; name a metric CRS in terrain.crs");
    if (std::abs(work.GetLinearUnits() - 1.0) > 1e-9)
        throw TerrainError(path + ": the CRS " + crs_label(wkt) + " has units of " +
                           std::to_string(work.GetLinearUnits()) + " m; debrisflow works in metres (name a metric CRS in terrain.crs)");

    double gt[6];
    if (ds->GetGeoTransform(gt) != CE_None) throw TerrainError(path + ": the raster has no geotransform");
    if (gt[2] != 0.0 || gt[4] != 0.0) throw TerrainError(path + ": rotated rasters are not supported (geotransform terms 2 and 4 must be 0)");
    if (!(gt[1] > 0.0) || !(gt[5] < 0.0))
        throw TerrainError(path + ": expected a north-up raster (positive x and negative y pixel size)");

    Raster r;
    r.nx = ds->GetRasterXSize();
    r.ny = ds->GetRasterYSize();
    r.x0 = gt[0];
    r.y0 = gt[3];
    r.dx = gt[1];
    r.dy = -gt[5];
    r.crs_wkt = wkt;
    // messages name cells of the grid read: after a reprojection, of the reprojected one
    r.source = warped ? path + " reprojected to " + crs_label(wkt) : path;
    r.z.assign(static_cast<std::size_t>(r.nx) * r.ny, 0.0);
    GDALRasterBand* band = ds->GetRasterBand(1);
    if (band->RasterIO(GF_Read, 0, 0, r.nx, r.ny, r.z.data(), r.nx, r.ny, GDT_Float64, 0, 0) != CE_None)
        throw TerrainError(path + ": cannot read the elevations" + last_gdal_error());
    int has_nd = 0;
    const double nd = band->GetNoDataValue(&has_nd);
    for (double& v : r.z)
        if ((has_nd && (v == nd || (std::isnan(nd) && std::isnan(v)))) || v < -1e30 || !std::isfinite(v)) v = Raster::nodata();
    return r;
}

void write_geotiff(const std::string& path, const Raster& r, const std::string& description) {
    write_map_geotiff(path, r, MapStyle{description, "", {}});
}

void write_map_geotiff(const std::string& path, const Raster& r, const MapStyle& style) {
    ensure_gdal();
    GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
    GDALDriver* cog = GetGDALDriverManager()->GetDriverByName("COG");
    if (!mem || !cog) throw TerrainError("GDAL has no MEM or COG driver");
    const bool classes = !style.classes.empty();
    DatasetPtr ds(mem->Create("", r.nx, r.ny, 1, classes ? GDT_Byte : GDT_Float32, nullptr));
    if (!ds) throw TerrainError(path + ": cannot prepare the map" + last_gdal_error());
    double gt[6] = {r.x0, r.dx, 0.0, r.y0, 0.0, -r.dy};
    ds->SetGeoTransform(gt);
    if (!r.crs_wkt.empty()) ds->SetProjection(r.crs_wkt.c_str());
    GDALRasterBand* band = ds->GetRasterBand(1);
    if (!style.description.empty()) band->SetDescription(style.description.c_str());
    if (!style.unit.empty()) band->SetUnitType(style.unit.c_str());
    CPLErr err = CE_None;
    if (classes) {
        band->SetNoDataValue(0.0);
        GDALColorTable ct;
        const GDALColorEntry none{0, 0, 0, 0};
        ct.SetColorEntry(0, &none);
        for (std::size_t k = 0; k < style.classes.size(); ++k) {
            const GDALColorEntry e{static_cast<short>(style.classes[k][0]), static_cast<short>(style.classes[k][1]),
                                   static_cast<short>(style.classes[k][2]), 255};
            ct.SetColorEntry(static_cast<int>(k + 1), &e);
        }
        band->SetColorTable(&ct);
        band->SetColorInterpretation(GCI_PaletteIndex);
        std::vector<std::uint8_t> buf(r.z.size());
        for (std::size_t i = 0; i < buf.size(); ++i)
            buf[i] = std::isfinite(r.z[i]) && r.z[i] >= 0.5 ? static_cast<std::uint8_t>(std::min(255.0, std::round(r.z[i]))) : 0;
        err = band->RasterIO(GF_Write, 0, 0, r.nx, r.ny, buf.data(), r.nx, r.ny, GDT_Byte, 0, 0);
    } else {
        band->SetNoDataValue(-9999.0);
        std::vector<float> buf(r.z.size());
        for (std::size_t i = 0; i < buf.size(); ++i) buf[i] = std::isfinite(r.z[i]) ? static_cast<float>(r.z[i]) : -9999.0f;
        err = band->RasterIO(GF_Write, 0, 0, r.nx, r.ny, buf.data(), r.nx, r.ny, GDT_Float32, 0, 0);
    }
    if (err != CE_None) throw TerrainError(path + ": cannot prepare the map" + last_gdal_error());
    const VsiMemFile mem_file(".tif");
    char** opts = nullptr;
    opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
    opts = CSLSetNameValue(opts, "RESAMPLING", classes ? "NEAREST" : "AVERAGE");
    opts = CSLSetNameValue(opts, "BLOCKSIZE", "256");
    DatasetPtr out(cog->CreateCopy(mem_file.name().c_str(), ds.get(), FALSE, opts, nullptr, nullptr));
    CSLDestroy(opts);
    if (!out) throw TerrainError(path + ": cannot make the GeoTIFF" + last_gdal_error());
    out.reset();  // closed (and flushed) before its bytes are taken
    mem_file.save(path);
}

}  // namespace debrisflow

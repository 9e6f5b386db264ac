// terrain/: DEM reading and reprojection, ASCII grids, nodata, the synthetic catchment,
// boundary particles from the surface, release volumes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <gdal_priv.h>

#include "debrisflow/core/particles.hpp"
#include "debrisflow/terrain/columns.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "debrisflow/terrain/release.hpp"
#include "debrisflow/terrain/synthetic_catchment.hpp"
#include "test_paths.hpp"

using namespace debrisflow;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = M_PI / 180.0;

// UTM forward projection on WGS 84 (Snyder 1987, USGS PP 1395, eqs. 8-9 to 8-10, 3-21):
// an independent check of the reprojection GDAL/PROJ does.
std::array<double, 2> utm_forward(double lon_deg, double lat_deg, int zone) {
    const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f), ep2 = e2 / (1 - e2), k0 = 0.9996;
    const double phi = lat_deg * kDeg, lam0 = (-183.0 + 6.0 * zone) * kDeg;
    const double N = a / std::sqrt(1 - e2 * std::sin(phi) * std::sin(phi));
    const double T = std::tan(phi) * std::tan(phi), C = ep2 * std::cos(phi) * std::cos(phi);
    const double A = (lon_deg * kDeg - lam0) * std::cos(phi);
    const double e4 = e2 * e2, e6 = e4 * e2;
    const double M = a * ((1 - e2 / 4 - 3 * e4 / 64 - 5 * e6 / 256) * phi - (3 * e2 / 8 + 3 * e4 / 32 + 45 * e6 / 1024) * std::sin(2 * phi) +
                          (15 * e4 / 256 + 45 * e6 / 1024) * std::sin(4 * phi) - (35 * e6 / 3072) * std::sin(6 * phi));
    const double x = k0 * N * (A + (1 - T + C) * std::pow(A, 3) / 6 + (5 - 18 * T + T * T + 72 * C - 58 * ep2) * std::pow(A, 5) / 120) + 500000.0;
    const double y = k0 * (M + N * std::tan(phi) * (A * A / 2 + (5 - T + 9 * C + 4 * C * C) * std::pow(A, 4) / 24 +
                                                      (61 - 58 * T + T * T + 600 * C - 330 * ep2) * std::pow(A, 6) / 720));
    return {x, y};
}

// A raster of a plane z = z0 + sx x + sy y (local map coordinates from (x0, y0)).
Raster plane(int nx, int ny, double cell, double slope_deg) {
    Raster r;
    r.nx = nx;
    r.ny = ny;
    r.dx = r.dy = cell;
    r.x0 = 500000.0;
    r.y0 = 4000000.0 + ny * cell;
    r.crs_wkt = crs_wkt_from("EPSG:32633", "test");
    r.source = "plane";
    r.z.resize(static_cast<std::size_t>(nx) * ny);
    for (int rr = 0; rr < ny; ++rr)
        for (int c = 0; c < nx; ++c) r.at(c, rr) = 1000.0 - (r.centre_x(c) - r.x0) * std::tan(slope_deg * kDeg);
    return r;
}

std::string tmp_dir(const std::string& name) {
    const fs::path p = fs::temp_directory_path() / ("debrisflow_" + name + "_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p.string();
}

}  // namespace

TEST(Dem, JacksboroIsReprojectedToItsUtmZone) {
    const std::string path = test::sample("jacksboro/jacksboro_dem_wgs84.tif");
    const Raster dem = read_dem(path);
    // The DEM's centre (-84.246, 36.590) lies in UTM zone 16 north.
    EXPECT_NE(crs_label(dem.crs_wkt).find("EPSG:32616"), std::string::npos) << crs_label(dem.crs_wkt);
    // messages name cells of the reprojected grid, and say so
    EXPECT_NE(dem.source.find("jacksboro_dem_wgs84.tif reprojected to EPSG:32616"), std::string::npos) << dem.source;

    // The source grid, read directly: 403 x 344 cells of 1/1200 deg from (-84.41375, 36.73292).
    GDALAllRegister();
    GDALDataset* src = static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly));
    ASSERT_NE(src, nullptr);
    double gt[6];
    src->GetGeoTransform(gt);
    const int nx = src->GetRasterXSize(), ny = src->GetRasterYSize();
    std::vector<double> z(static_cast<std::size_t>(nx) * ny);
    ASSERT_EQ(src->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, nx, ny, z.data(), nx, ny, GDT_Float64, 0, 0), CE_None);
    GDALClose(src);

    // Extent in metres: the valid cells along the middle row and column span the geographic
    // extent projected with Snyder's formulas (tolerance 1%: the cell edges of the warped grid).
    const double lat_mid = gt[3] + 0.5 * ny * gt[5], lon_mid = gt[0] + 0.5 * nx * gt[1];
    const auto w = utm_forward(gt[0], lat_mid, 16), e = utm_forward(gt[0] + nx * gt[1], lat_mid, 16);
    const auto n = utm_forward(lon_mid, gt[3], 16), s = utm_forward(lon_mid, gt[3] + ny * gt[5], 16);
    const double width = std::hypot(e[0] - w[0], e[1] - w[1]), height = std::hypot(n[0] - s[0], n[1] - s[1]);
    EXPECT_NEAR(width, 30.0e3, 0.5e3);  // 403 cells of ~74 m
    EXPECT_NEAR(height, 31.8e3, 0.5e3); // 344 cells of ~93 m
    int row_valid = 0, col_valid = 0, cm = -1, rm = -1;
    dem.cell_of(0.5 * (w[0] + e[0]), 0.5 * (w[1] + e[1]), cm, rm);
    ASSERT_GE(cm, 0);
    for (int c = 0; c < dem.nx; ++c) row_valid += std::isfinite(dem.at(c, rm));
    for (int r = 0; r < dem.ny; ++r) col_valid += std::isfinite(dem.at(cm, r));
    EXPECT_NEAR(row_valid * dem.dx, width, 0.01 * width);
    EXPECT_NEAR(col_valid * dem.dy, height, 0.01 * height);
    std::printf("extent: %.0f m x %.0f m (Snyder) vs %.0f m x %.0f m (valid cells, %.2f m cells)\n", width, height,
                row_valid * dem.dx, col_valid * dem.dy, dem.dx);

    // A known cell's position: the summit (highest source cell) lands where Snyder puts it.
    std::size_t top = 0;
    for (std::size_t k = 0; k < z.size(); ++k)
        if (z[k] > z[top]) top = k;
    const int tc = static_cast<int>(top % nx), tr = static_cast<int>(top / nx);
    const auto peak = utm_forward(gt[0] + (tc + 0.5) * gt[1], gt[3] + (tr + 0.5) * gt[5], 16);
    // A known cell's elevation: bilinear resampling reproduces planar ground exactly, so take
    // the source cell whose 3x3 neighbourhood is closest to a plane; the reprojected DEM at its
    // Snyder position gives its elevation within the plane misfit + 0.5 m.
    double best_misfit = 1e300;
    int pc = 0, pr = 0;
    for (int r = 20; r < ny - 20; r += 3)
        for (int c = 20; c < nx - 20; c += 3) {
            auto at_src = [&](int dc, int dr) { return z[static_cast<std::size_t>(r + dr) * nx + c + dc]; };
            const double sx = (at_src(1, 0) - at_src(-1, 0)) / 2, sy = (at_src(0, 1) - at_src(0, -1)) / 2;
            if (std::abs(sx) + std::abs(sy) < 5.0) continue;  // a slope, not a flat
            double mis = 0;
            for (int dr = -1; dr <= 1; ++dr)
                for (int dc = -1; dc <= 1; ++dc) mis = std::max(mis, std::abs(at_src(dc, dr) - (at_src(0, 0) + sx * dc + sy * dr)));
            if (mis < best_misfit) { best_misfit = mis; pc = c; pr = r; }
        }
    const auto known = utm_forward(gt[0] + (pc + 0.5) * gt[1], gt[3] + (pr + 0.5) * gt[5], 16);
    const Raster::Sample at = dem.sample(known[0], known[1]);
    ASSERT_TRUE(at.ok);
    EXPECT_NEAR(at.value, z[static_cast<std::size_t>(pr) * nx + pc], best_misfit + 0.5)
        << "cell (" << pc << ", " << pr << "), plane misfit " << best_misfit << " m";
    std::printf("known cell (%d, %d): %.2f m in the source, %.2f m reprojected at its UTM position (misfit %.2f m)\n", pc,
                pr, z[static_cast<std::size_t>(pr) * nx + pc], at.value, best_misfit);
    std::size_t wtop = 0;
    for (std::size_t k = 0; k < dem.z.size(); ++k)
        if (std::isfinite(dem.z[k]) && (!std::isfinite(dem.z[wtop]) || dem.z[k] > dem.z[wtop])) wtop = k;
    const double wx = dem.centre_x(static_cast<int>(wtop % dem.nx)), wy = dem.centre_y(static_cast<int>(wtop / dem.nx));
    EXPECT_LT(std::hypot(wx - peak[0], wy - peak[1]), 1.5 * std::hypot(dem.dx, dem.dy));
    std::printf("summit: %.1f m from its Snyder position (cells of %.1f m)\n", std::hypot(wx - peak[0], wy - peak[1]), dem.dx);
}

TEST(Dem, AsciiGridWithNodata) {
    const std::string dir = tmp_dir("asc");
    const std::string path = dir + "/dem.asc";
    {
        std::ofstream o(path);
        o << "ncols 5\nnrows 4\nxllcorner 1000\nyllcorner 2000\ncellsize 10\nNODATA_value -9999\n";
        o << "10 11 12 -9999 14\n20 21 22 23 24\n30 31 32 33 34\n40 41 42 43 44\n";
    }
    try {
        read_dem(path);
        FAIL() << "a grid without CRS needs terrain.crs";
    } catch (const TerrainError& e) {
        EXPECT_NE(std::string(e.what()).find("has no CRS"), std::string::npos) << e.what();
    }
    const Raster dem = read_dem(path, {"EPSG:32633"});
    ASSERT_EQ(dem.nx, 5);
    ASSERT_EQ(dem.ny, 4);
    // cell (column 2, row 1) holds 22 and is centred at (1025, 2025)
    EXPECT_NEAR(dem.centre_x(2), 1025.0, 1e-9);
    EXPECT_NEAR(dem.centre_y(1), 2025.0, 1e-9);
    EXPECT_NEAR(dem.sample(1025.0, 2025.0).value, 22.0, 1e-9);
    EXPECT_TRUE(std::isnan(dem.at(3, 0)));
    // nodata outside the area of interest is ignored, inside it is an error naming the cell
    EXPECT_NO_THROW(make_columns(dem, {rectangle(1000, 2000, 1050, 2020)}, 2.0));
    try {
        make_columns(dem, {rectangle(1000, 2000, 1050, 2040)}, 2.0);
        FAIL() << "nodata inside the area of interest";
    } catch (const TerrainError& e) {
        EXPECT_NE(std::string(e.what()).find("column 3, row 0"), std::string::npos) << e.what();
    }
    try {
        make_columns(dem, {rectangle(990, 2000, 1050, 2020)}, 2.0);
        FAIL() << "area of interest beyond the DEM";
    } catch (const TerrainError& e) {
        EXPECT_NE(std::string(e.what()).find("reaches beyond the DEM"), std::string::npos) << e.what();
    }
    // the same grid without its NODATA_value line: -9999 is then an elevation, far below any
    // ground (kLowestGround), and an error naming it, not a pit 10 km deep
    {
        std::ofstream o(dir + "/undeclared.asc");
        o << "ncols 5\nnrows 4\nxllcorner 1000\nyllcorner 2000\ncellsize 10\n";
        o << "10 11 12 -9999 14\n20 21 22 23 24\n30 31 32 33 34\n40 41 42 43 44\n";
    }
    const Raster undeclared = read_dem(dir + "/undeclared.asc", {"EPSG:32633"});
    EXPECT_NO_THROW(make_columns(undeclared, {rectangle(1000, 2000, 1050, 2020)}, 2.0));
    try {
        make_columns(undeclared, {rectangle(1000, 2000, 1050, 2040)}, 2.0);
        FAIL() << "an undeclared nodata value inside the area of interest";
    } catch (const TerrainError& e) {
        EXPECT_NE(std::string(e.what()).find("undeclared.asc: elevation -"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("expected elevations in [-500, 9000] m; an undeclared nodata value"), std::string::npos)
            << e.what();
        EXPECT_EQ(std::string(e.what()).find("in cm"), std::string::npos) << e.what();  // -9999 is no unit mistake
    }
    // a DEM in cm (1125 m as 112500): the message names the unit too
    {
        std::ofstream o(dir + "/cm.asc");
        o << "ncols 5\nnrows 4\nxllcorner 1000\nyllcorner 2000\ncellsize 10\n";
        for (int r = 0; r < 4; ++r) o << "112500 112510 112520 112530 112540\n";
    }
    try {
        make_columns(read_dem(dir + "/cm.asc", {"EPSG:32633"}), {rectangle(1000, 2000, 1050, 2040)}, 2.0);
        FAIL() << "elevations in cm";
    } catch (const TerrainError& e) {
        EXPECT_NE(std::string(e.what()).find("or elevations in cm (or another unit)"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

TEST(Dem, MissingAndForeignUnits) {
    EXPECT_THROW(read_dem("/nonexistent/dem.tif"), TerrainError);
    // a DEM in a CRS with feet (EPSG:2277, Texas Central ftUS) is refused
    const std::string dir = tmp_dir("ft");
    Raster r = plane(10, 10, 5.0, 10.0);
    r.crs_wkt = crs_wkt_from("EPSG:2277", "test");
    write_geotiff(dir + "/ft.tif", r);
    try {
        read_dem(dir + "/ft.tif");
        FAIL() << "feet accepted";
    } catch (const TerrainError& e) {
        EXPECT_NE(std::string(e.what()).find("metres"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

// A DEM cut short (a partial copy or download) is named as truncated at every length, never as
// "no CRS" because the cut fell in its header's georeferencing.
TEST(Dem, ATruncatedFileIsNamedAsTruncated) {
    const std::string dir = tmp_dir("truncated");
    const std::string whole = test::sample("torrent/torrent.tif");
    const std::string bytes = test::read_file(whole);
    ASSERT_GT(bytes.size(), 100000u);
    for (std::size_t n : {100ul, 400ul, 1000ul, 20000ul, bytes.size() - 10}) {
        const std::string cut = dir + "/cut.tif";
        std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(n));
        try {
            read_dem(cut);
            ADD_FAILURE() << n << " bytes read as a DEM";
        } catch (const TerrainError& e) {
            const std::string m = e.what();
            EXPECT_TRUE(m.find("truncated or damaged") != std::string::npos || m.find("not a raster GDAL can read") != std::string::npos)
                << n << " bytes: " << m;
            EXPECT_EQ(m.find("no CRS"), std::string::npos) << n << " bytes: " << m;
        }
    }
    fs::remove_all(dir);
}

// A polygon's ring crossing or touching itself is found, with where (the release, platform,
// basin and area-of-interest polygons are refused with it).
TEST(Polygon, SelfIntersectionsAreFound) {
    Point2 at;
    EXPECT_FALSE(ring_self_intersection({{0, 0}, {4, 0}, {4, 3}, {0, 3}}, at));
    EXPECT_FALSE(ring_self_intersection({{0, 0}, {4, 0}, {4, 3}, {0, 3}, {0, 0}}, at));  // closed with the first point
    EXPECT_FALSE(ring_self_intersection({{0, 0}, {4, 0}, {2, 1}, {4, 3}, {0, 3}}, at));  // concave
    ASSERT_TRUE(ring_self_intersection({{0, 0}, {4, 4}, {4, 0}, {0, 4}}, at));        // bow tie
    EXPECT_NEAR(at.x, 2.0, 1e-12);
    EXPECT_NEAR(at.y, 2.0, 1e-12);
    EXPECT_TRUE(ring_self_intersection({{0, 0}, {4, 0}, {4, 3}, {2, 0}, {0, 3}}, at));  // a vertex on an edge
    EXPECT_TRUE(ring_self_intersection({{0, 0}, {4, 0}, {2, 0}, {2, 3}}, at));          // folds back on itself
    // a detailed outline (20000 vertices on a circle of radius 100 m) is simple; moving one
    // vertex across the centre to the far side makes its two edges cross the circle there
    Ring circle;
    for (int k = 0; k < 20000; ++k) circle.push_back({100 * std::cos(2 * M_PI * k / 20000), 100 * std::sin(2 * M_PI * k / 20000)});
    EXPECT_FALSE(ring_self_intersection(circle, at));
    circle[0] = {-150, 0};
    ASSERT_TRUE(ring_self_intersection(circle, at));
    EXPECT_NEAR(std::hypot(at.x, at.y), 100.0, 1.0);  // where the moved edges cross the circle
}

TEST(SyntheticCatchment, ReachSlopesAndGeoTiffRoundTrip) {
    const CatchmentParams p;
    const Raster dem = synthetic_catchment(p);
    // Thalweg slopes in the middle of each reach, from the DEM cells on the valley axis
    // (the axis lies on a cell edge: average the two rows beside it).
    const int r = dem.ny / 2;
    auto axis = [&](double x) {
        const int c = static_cast<int>(x / p.cell);
        return 0.5 * (dem.at(c, r) + dem.at(c, r - 1));
    };
    auto slope = [&](double xa, double xb) { return std::atan((axis(xa) - axis(xb)) / (xb - xa)) / kDeg; };
    EXPECT_NEAR(slope(40, 200), p.upper_slope_deg, 0.3);
    EXPECT_NEAR(slope(300, 420), p.middle_slope_deg, 0.3);
    EXPECT_NEAR(slope(500, 620), p.fan_slope_deg, 0.3);
    EXPECT_NEAR(slope(700, 800), p.village_slope_deg, 0.3);
    // GeoTIFF out and in: same grid, same CRS, same values (Float32)
    const std::string dir = tmp_dir("synth");
    write_geotiff(dir + "/c.tif", dem, "elevation");
    const Raster back = read_dem(dir + "/c.tif");
    EXPECT_TRUE(same_crs(back.crs_wkt, dem.crs_wkt));
    EXPECT_EQ(back.nx, dem.nx);
    EXPECT_EQ(back.ny, dem.ny);
    EXPECT_NEAR(back.x0, dem.x0, 1e-6);
    EXPECT_NEAR(back.y0, dem.y0, 1e-6);
    EXPECT_NEAR(back.dx, dem.dx, 1e-9);
    double worst = 0;
    for (std::size_t k = 0; k < dem.z.size(); ++k) worst = std::max(worst, std::abs(back.z[k] - dem.z[k]));
    EXPECT_LT(worst, 1e-3);
    // the sample DEM in data-samples/ is this generator's output with the default parameters
    const Raster sample = read_dem(test::sample("catchment/catchment.tif"));
    ASSERT_EQ(sample.z.size(), dem.z.size());
    worst = 0;
    for (std::size_t k = 0; k < dem.z.size(); ++k) worst = std::max(worst, std::abs(sample.z[k] - dem.z[k]));
    EXPECT_LT(worst, 1e-3);
    fs::remove_all(dir);
}

TEST(SyntheticCatchment, TheFlumeSampleIsTheGeneratorsOutput) {
    // data-samples/flume/flume.tif: the parameters in data-samples/flume/SOURCE.md
    CatchmentParams p;
    p.cell = 0.01;
    p.width = 0.6;
    p.upper_length = 1.6;
    p.upper_slope_deg = 35;
    p.middle_length = 0.8;
    p.middle_slope_deg = 15;
    p.fan_length = 0.4;
    p.fan_slope_deg = 3;
    p.village_length = 0.2;
    p.village_slope_deg = 2;
    p.transition = 0.1;
    p.channel_half_width = 0.15;
    p.channel_depth = 0.12;
    p.outlet_elevation = 10;
    const Raster dem = synthetic_catchment(p);
    const Raster sample = read_dem(test::sample("flume/flume.tif"));
    ASSERT_EQ(sample.z.size(), dem.z.size());
    double worst = 0;
    for (std::size_t k = 0; k < dem.z.size(); ++k) worst = std::max(worst, std::abs(sample.z[k] - dem.z[k]));
    EXPECT_LT(worst, 1e-5);  // float GeoTIFF around 10 m
    // the upper reach falls at 35 degrees along the thalweg
    const double drop = catchment_thalweg(p, 0.3) - catchment_thalweg(p, 1.3);
    EXPECT_NEAR(std::atan(drop / 1.0) * 180 / M_PI, 35.0, 0.1);
}

TEST(MapGeoTiff, ClassesAreColouredBytesAndEveryMapIsACloudOptimizedGeoTiff) {
    const std::string dir = (std::filesystem::temp_directory_path() / "debrisflow_map_geotiff").string();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    Raster r;
    r.nx = r.ny = 600;
    r.x0 = 500000.0;
    r.y0 = 5000600.0;
    r.dx = r.dy = 1.0;
    r.crs_wkt = crs_wkt_from("EPSG:32632", "test");
    r.z.assign(600 * 600, 0.0);
    for (int k = 0; k < 600 * 600; ++k) r.z[k] = k % 4;  // classes 0..3
    r.z[5] = Raster::nodata();
    write_map_geotiff(dir + "/intensity.tif", r, {"intensity", "", {{{255, 230, 0}}, {{0, 90, 255}}, {{230, 0, 0}}}});
    write_map_geotiff(dir + "/depth.tif", r, {"depth [m]", "m", {}});
    GDALAllRegister();
    for (const char* f : {"intensity.tif", "depth.tif"}) {
        std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(GDALOpen((dir + "/" + f).c_str(), GA_ReadOnly)));
        ASSERT_TRUE(ds) << f;
        GDALRasterBand* b = ds->GetRasterBand(1);
        const char* layout = ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE");
        EXPECT_STREQ(layout ? layout : "", "COG") << f;
        EXPECT_GT(b->GetOverviewCount(), 0) << f;
        int bx = 0, by = 0;
        b->GetBlockSize(&bx, &by);
        EXPECT_EQ(bx, 256);
        EXPECT_EQ(by, 256);
        int has = 0;
        const double nodata = b->GetNoDataValue(&has);
        EXPECT_TRUE(has);
        if (std::string(f) == "intensity.tif") {
            EXPECT_EQ(b->GetRasterDataType(), GDT_Byte);
            EXPECT_NEAR(nodata, 0.0, 1e-9);
            ASSERT_NE(b->GetColorTable(), nullptr);
            EXPECT_EQ(b->GetColorTable()->GetColorEntry(3)->c1, 230);  // high: red
            EXPECT_EQ(b->GetColorTable()->GetColorEntry(1)->c2, 230);  // low: yellow
        } else {
            EXPECT_EQ(b->GetRasterDataType(), GDT_Float32);
            EXPECT_STREQ(b->GetUnitType(), "m");
            EXPECT_NEAR(nodata, -9999.0, 1e-9);
        }
    }
    // the values read back: class 3 at cell 3, nodata (NaN) at cell 5
    const Raster back = read_dem(dir + "/depth.tif");
    EXPECT_NEAR(back.z[3], 3.0, 1e-6);
    EXPECT_FALSE(std::isfinite(back.z[5]));
    std::filesystem::remove_all(dir);
}

TEST(SyntheticCatchment, TheDemoTorrentIsTheGeneratorsOutput) {
    // data-samples/torrent/torrent.tif: the parameters in data-samples/torrent/SOURCE.md
    CatchmentParams p;
    p.cell = 1.0;
    p.width = 150;
    p.upper_length = 90;
    p.upper_slope_deg = 16;
    p.middle_length = 75;
    p.middle_slope_deg = 9;
    p.fan_length = 75;
    p.fan_slope_deg = 5;
    p.village_length = 60;
    p.village_slope_deg = 2;
    p.transition = 15;
    p.channel_half_width = 6;
    p.channel_depth = 5;
    const Raster dem = synthetic_catchment(p);
    const Raster sample = read_dem(test::sample("torrent/torrent.tif"));
    ASSERT_EQ(sample.z.size(), dem.z.size());
    double worst = 0;
    for (std::size_t k = 0; k < dem.z.size(); ++k) worst = std::max(worst, std::abs(sample.z[k] - dem.z[k]));
    EXPECT_LT(worst, 1e-3);  // float GeoTIFF around 1000 m
    // the upper channel falls at 16 degrees along the thalweg, away from the transitions
    const double drop = catchment_thalweg(p, 10.0) - catchment_thalweg(p, 70.0);
    EXPECT_NEAR(std::atan(drop / 60.0) * 180 / M_PI, 16.0, 0.1);
}

TEST(TerrainParticles, FollowTheSurfaceAndCoverTheSupport) {
    for (double slope : {0.0, 30.0}) {
        const Raster dem = plane(60, 40, 2.0, slope);
        const double dp = 1.0, support = 2 * 1.73 * dp;
        const ColumnGrid cols = make_columns(dem, {rectangle(500010, 4000010, 500110, 4000070)}, dp);
        ParticleSet ps;
        const StackStats st = add_terrain_particles(ps, cols, support, 2000.0, 0);
        ASSERT_GT(st.particles, 0u);
        // top particle of every column on the interpolated surface (within dp/2)
        std::map<std::pair<int, int>, std::vector<double>> by_column;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            int a, b;
            ASSERT_TRUE(cols.column_of(ps.x[i] + cols.frame.ox, ps.y[i] + cols.frame.oy, a, b));
            by_column[{a, b}].push_back(ps.z[i] + cols.frame.oz);
        }
        double worst = 0;
        for (const auto& [ab, zs] : by_column) {
            const double top = *std::max_element(zs.begin(), zs.end());
            const double surf = dem.sample(cols.map_x(ab.first), cols.map_y(ab.second)).value;
            worst = std::max(worst, std::abs(top - surf));
        }
        EXPECT_LT(worst, 0.5 * dp) << slope << " deg";
        std::printf("%.0f deg: top particles within %.2e m of the surface\n", slope, worst);
        // coverage: a fluid particle stays at least dp/2 (normal) above the top layer, so its
        // support reaches support - dp/2 below the surface: every point down to that depth,
        // along the inward normal, has a boundary particle within dp
        const double t = std::tan(slope * kDeg), c = std::cos(slope * kDeg);
        const double nrm[3] = {-std::sin(slope * kDeg), 0.0, -c};  // into the ground (z = -t x)
        double worst_gap = 0;
        for (double u = 30.0; u < 90.0; u += 7.3)
            for (double v = 25.0; v < 55.0; v += 6.1)
                for (double d = 0.0; d <= support - 0.5 * dp; d += 0.25 * dp) {
                    const double px = 500000.0 + u + d * nrm[0], py = 4000000.0 + v;
                    const double pz = 1000.0 - u * t + d * nrm[2];
                    double best = 1e300;
                    int a0, b0;
                    cols.column_of(px, py, a0, b0);
                    for (int da = -2; da <= 2; ++da)
                        for (int db = -2; db <= 2; ++db) {
                            auto it = by_column.find({a0 + da, b0 + db});
                            if (it == by_column.end()) continue;
                            const double dx = cols.map_x(a0 + da) - px, dy = cols.map_y(b0 + db) - py;
                            for (double zz : it->second) best = std::min(best, std::sqrt(dx * dx + dy * dy + (zz - pz) * (zz - pz)));
                        }
                    worst_gap = std::max(worst_gap, best);
                }
        EXPECT_LT(worst_gap, dp) << slope << " deg";
        std::printf("%.0f deg: largest gap below the surface %.3f dp\n", slope, worst_gap / dp);
    }
}

TEST(Release, RealisedVolumeMatchesTheRequestWithin2Percent) {
    const Raster dem = synthetic_catchment(CatchmentParams{});
    const double X0 = 600000.0, Y0 = 5100150.0, dp = 1.0;
    const ColumnGrid cols = make_columns(dem, {rectangle(X0, Y0 - 40, X0 + 200, Y0 + 40)}, dp);
    // a triangle across the channel: area 0.5 * 50 * 24 = 600 m2
    Polygon tri;
    tri.outer = {{X0 + 30, Y0 - 12}, {X0 + 80, Y0 - 12}, {X0 + 55, Y0 + 12}};
    const double area = 600.0;
    for (double depth : {2.5, 3.7}) {
        const ReleasePlan plan = plan_release(cols, {{tri}, depth, 0.0}, {});
        EXPECT_NEAR(plan.realised_volume_m3, area * depth, 0.02 * area * depth) << "depth " << depth;
        std::printf("depth %.1f m: requested %.1f m3 (polygon area x depth), realised %.1f m3\n", depth, area * depth,
                    plan.realised_volume_m3);
        // dithering: every column holds floor or ceil of depth/dp
        for (std::size_t k = 0; k < plan.count.size(); ++k)
            if (plan.count[k] > 0) {
                EXPECT_LE(std::abs(plan.count[k] - depth / dp), 1.0);
            }
    }
    const ReleasePlan byvol = plan_release(cols, {{tri}, 0.0, 1234.0}, {});
    EXPECT_NEAR(byvol.realised_volume_m3, 1234.0, 0.02 * 1234.0);
    // the particles: fluid in the columns from ground + dp up, hydrostatic density
    ParticleSet ps;
    add_terrain_particles(ps, cols, 3.46, 2000.0, 0);
    add_release_particles(ps, cols, byvol, 2000.0, 9.81, 40.0);
    EXPECT_EQ(ps.count(Kind::Fluid), byvol.particles);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid) continue;
        const double g = dem.sample(ps.x[i] + cols.frame.ox, ps.y[i] + cols.frame.oy).value - cols.frame.oz;
        EXPECT_GE(ps.z[i], g + 0.99 * dp);
        EXPECT_GE(ps.rho[i], 2000.0f);
    }
    // a polygon on no column
    Polygon away = rectangle(X0 + 500, Y0, X0 + 510, Y0 + 10);
    EXPECT_THROW(plan_release(cols, {{away}, 1.0, 0.0}, {}), TerrainError);
}


// Terrain case files ([terrain], [release], structures): a good case builds its scene; errors
// name the file and the key; the sample on the real geographic DEM is reprojected and built.
#include <gtest/gtest.h>

#include <string>

#include "debrisflow/scenarios/case_file.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "test_support.hpp"

using namespace debrisflow;

namespace {
// A terrain case in data-samples/catchment/ from TOML text (paths resolve there).
std::string case_error(const std::string& text) {
    try {
        parse_case(text, test::sample("catchment/inline.toml"));
    } catch (const CaseError& e) {
        return e.what();
    }
    return "";
}
const std::string kBase = R"(
[material]
rho0 = 2000.0
rheology = "modified_hbp"
mu = 97.0
m = 0.15
phi_deg = 20.0
c = 4000.0
[numerics]
dp = 2.0
[output]
end_time = 1.0
)";
}  // namespace

TEST(TerrainCaseErrors, NameTheFileAndKey) {
    const std::string terrain = "[terrain]\ndem = \"catchment.tif\"\naoi = [600000, 5100110, 600300, 5100190]\n";
    const std::string release = "[release]\nfile = \"release.geojson\"\ndepth = 3.0\n";
    // a good case loads, with its particle counts
    const CaseDefinition ok = parse_case(terrain + release + kBase, test::sample("catchment/inline.toml"));
    ASSERT_TRUE(ok.terrain);
    EXPECT_GT(ok.terrain->plan.particles, 0u);
    EXPECT_EQ(ok.body_names().front(), "terrain");

    auto expect = [&](const std::string& text, const std::string& needle) {
        const std::string e = case_error(text);
        EXPECT_NE(e.find(needle), std::string::npos) << "expected '" << needle << "' in: " << e;
        EXPECT_NE(e.find("inline.toml"), std::string::npos) << e;
    };
    expect("[terrain]\ndem = \"missing.tif\"\naoi = [0, 0, 1, 1]\n" + release + kBase, "DEM file not found");
    expect(terrain + release + kBase + "[[check_dam]]\nname = \"D\"\ncrest = [[600100, 5100120], [600100, 5100180]]\nheight = 8\nheigth = 8\n",
           "unknown key 'check_dam[0].heigth'");
    expect(terrain + release + kBase + "[[check_dam]]\nname = \"D\"\ncrest = [[600100, 5100120], [600100, 5100180]]\nheight = -8\n",
           "key 'check_dam[0].height': expected a number in (0, 200] [m]");
    expect(terrain + release + kBase + "[[check_dam]]\nname = \"D\"\ncrest = [[600100, 5100120], [600100, 5100300]]\nheight = 8\n",
           "check dam 'D': its footprint");
    expect(terrain + "[release]\npolygon = [[600500, 5100140], [600520, 5100140], [600520, 5100160]]\ndepth = 2\n" + kBase,
           "release polygon reaches outside the area of interest");
    expect(terrain + "[release]\nfile = \"release.geojson\"\ndepth = 3.0\nvolume = 10\n" + kBase, "either depth");
    expect(terrain + release + kBase + "[[check_dam]]\nname = \"Nope\"\nfile = \"dams.geojson\"\n",
           "one feature with name = 'Nope'");
    expect(terrain + release + kBase + "[[fluid]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n", "not allowed in a terrain case");
    expect(terrain + release + kBase + "[physics]\ngravity = [1.0, 0.0, -9.8]\n", "expected [0, 0, -g] on terrain");
    expect(terrain + "[release]\nfile = \"village.geojson\"\nfeature = \"Village\"\ndepth = 1\n" + kBase,
           "release polygon reaches outside");
    // a layer without CRS whose coordinates are not in the DEM's CRS (lon/lat degrees)
    expect(terrain + release + kBase + "[[check_dam]]\nname = \"D\"\ncrest = [[11.3, 46.0], [11.4, 46.0]]\nheight = 8\n",
           "does not touch the DEM");
}

// A release fewer than 4 particles deep is named in a warning (check, run and summary.json):
// 3 m at dp = 2 m is 1.5 particles; 8 m is 4.
TEST(TerrainCase, AShallowReleaseWarnsThatItsFiguresAreNotResolved) {
    const std::string terrain = "[terrain]\ndem = \"catchment.tif\"\naoi = [600000, 5100110, 600300, 5100190]\n";
    auto warnings = [&](double depth) {
        const CaseDefinition c = parse_case(terrain + "[release]\nfile = \"release.geojson\"\ndepth = " + std::to_string(depth) +
                                                "\n" + kBase,
                                            test::sample("catchment/inline.toml"));
        std::string all;
        for (const auto& w : c.terrain->warnings) all += w + "\n";
        return all;
    };
    const std::string shallow = warnings(3.0);
    EXPECT_NE(shallow.find("the release is 1.5 particles deep"), std::string::npos) << shallow;
    EXPECT_NE(shallow.find("use dp <= 0.75 m"), std::string::npos) << shallow;
    EXPECT_EQ(warnings(8.0).find("particles deep"), std::string::npos);
}

TEST(Dem, JacksboroReleaseExampleBuilds) {
    // the sample case on the real geographic DEM: reprojected, particles made, volume kept
    const CaseDefinition c = test::load_sample("jacksboro/release_example.toml");
    ASSERT_TRUE(c.terrain);
    EXPECT_NE(crs_label(c.terrain->dem.crs_wkt).find("EPSG:32616"), std::string::npos);
    EXPECT_NEAR(c.terrain->plan.realised_volume_m3, 100000.0, 2000.0);
    EXPECT_GT(c.terrain->terrain.particles, 100000u);
}

// Terrain case files ([terrain], [release], structures): a good case builds its scene; errors
// name the file and the key; the sample on the real geographic DEM is reprojected and built.
#include <gtest/gtest.h>
#include <algorithm>
#include <limits>
#include <unistd.h>
#include <fstream>

#include <filesystem>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include <ogr_spatialref.h>

#include "debrisflow/scenarios/case_file.hpp"
#include "debrisflow/scenarios/run_case.hpp"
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
    expect("[terrain]\ndem = \"missing.tif\"\naoi = [0, 0, 1, 1]\n" + release + kBase,
           "key 'terrain.dem': expected a readable DEM in a metric CRS: ");
    expect("[terrain]\ndem = \"missing.tif\"\naoi = [0, 0, 1, 1]\n" + release + kBase, "missing.tif: raster file not found");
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
    // both an inline crest and a layer: named as such before the layer is looked up (a missing one here)
    expect(terrain + release + kBase + "[[check_dam]]\nname = \"D\"\ncrest = [[600100, 5100120], [600100, 5100180]]\n"
                                       "file = \"no_such.geojson\"\nheight = 8\n",
           "key 'check_dam[0].crest': expected either crest or file, not both");
    // a polygon layer given for a dam's crest: the file and what it holds
    expect(terrain + release + kBase + "[[check_dam]]\nname = \"D\"\nfile = \"release.geojson\"\nheight = 8\n",
           "release.geojson; it holds 1 polygon and 0 lines");
    expect(terrain + release + kBase + "[[fluid]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n", "not allowed in a terrain case");
    expect(terrain + release + kBase + "[physics]\ngravity = [1.0, 0.0, -9.8]\n", "expected [0, 0, -g] on terrain");
    expect(terrain + "[release]\nfile = \"village.geojson\"\nfeature = \"Village\"\ndepth = 1\n" + kBase,
           "release polygon reaches outside");
    expect(terrain + "[release]\nfile = \"village.geojson\"\nfeature = \"Village\"\ndepth = 1\n" + kBase,
           "the area [600000, 5100110] - [600300, 5100190]; check the coordinates and their CRS)");
    // a GeoJSON in map coordinates but without its "crs" member is read as lon/lat: the message says so
    const std::string nocrs = (std::filesystem::temp_directory_path() / ("nocrs_" + std::to_string(::getpid()) + ".geojson")).string();
    std::ofstream(nocrs) << R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry":
        {"type": "Polygon", "coordinates": [[[600010, 5100140], [600030, 5100140], [600030, 5100160], [600010, 5100140]]]}}]})";
    expect(terrain + "[release]\nfile = \"" + nocrs + "\"\ndepth = 1\n" + kBase, "without a \"crs\" member is read as WGS 84");
    // ... and one that declares WGS 84 but holds metres: its declaration is named instead
    std::ofstream(nocrs) << R"({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:OGC:1.3:CRS84"}},
        "features": [{"type": "Feature", "properties": {}, "geometry":
        {"type": "Polygon", "coordinates": [[[600010, 5100140], [600030, 5100140], [600030, 5100160], [600010, 5100140]]]}}]})";
    expect(terrain + "[release]\nfile = \"" + nocrs + "\"\ndepth = 1\n" + kBase, "the layer declares");
    std::filesystem::remove(nocrs);
    // a release layer of several features without a name to pick one, or a feature that is a line
    expect(terrain + "[release]\nfile = \"sections.geojson\"\ndepth = 1\n" + kBase,
           "key 'release.file': expected one feature in");
    expect(terrain + "[release]\nfile = \"sections.geojson\"\ndepth = 1\n" + kBase, "give its name (feature = \"...\"");
    expect(terrain + "[release]\nfile = \"sections.geojson\"\nfeature = \"S1\"\ndepth = 1\n" + kBase,
           "key 'release.file': expected a feature with a polygon in");
    expect(terrain + "[release]\nfile = \"sections.geojson\"\nfeature = \"S1\"\ndepth = 1\n" + kBase, "sections.geojson, got a line");
    // a layer without CRS whose coordinates are not in the DEM's CRS (lon/lat degrees)
    expect(terrain + release + kBase + "[[check_dam]]\nname = \"D\"\ncrest = [[11.3, 46.0], [11.4, 46.0]]\nheight = 8\n",
           "does not touch the DEM");
    // pressure points: off the dam's face (150 m away), below the ground (a height given for an
    // elevation), or two of one name
    const std::string dam = "[[check_dam]]\nname = \"D\"\ncrest = [[600100, 5100120], [600100, 5100180]]\nheight = 8\n";
    auto point = [&](const std::string& name, const std::string& xyz) {
        return "[[pressure_point]]\nstructure = \"D\"\nname = \"" + name + "\"\npoint = [" + xyz + "]\n";
    };
    const double z = ok.terrain->edited.sample(600098.0, 5100150.0).value + 1.0;  // 1 m up the upstream face
    const std::string on_face = "600098.0, 5100150.0, " + std::to_string(z);
    EXPECT_NO_THROW(parse_case(terrain + release + kBase + dam + point("P", on_face), test::sample("catchment/inline.toml")));
    expect(terrain + release + kBase + dam + point("P", "600250.0, 5100150.0, " + std::to_string(z)),
           "key 'pressure_point[0].point': expected a point on the face of 'D'");
    expect(terrain + release + kBase + dam + point("P", "600098.0, 5100150.0, 1.0"),
           "not a height above the ground");
    expect(terrain + release + kBase + dam + point("P", on_face) + point("P", on_face),
           "key 'pressure_point[1].name': expected a name of its own: 'P' names another pressure point");
    // names the result files could not carry (a comma split the sections' CSV header, a slash an
    // HDF5 path), a section named as the dam's own approach section (the run failed at its very end
    // writing run.h5), a section line of length 0 (every figure 0), a protected zone of area 0,
    // a high intensity threshold under the medium class's default
    expect(terrain + release + kBase + "[[check_dam]]\nname = \"Dam,2\"\ncrest = [[600100, 5100120], [600100, 5100180]]\nheight = 8\n",
           "key 'check_dam[0].name': expected a name without commas, quotes, slashes or control characters");
    const std::string section = "[[section]]\nname = \"%\"\nline = [[600200.0, 5100115.0], [600200.0, 5100185.0]]\n";
    auto section_named = [&](const std::string& name) { return std::string(section).replace(section.find('%'), 1, name); };
    expect(terrain + release + kBase + section_named("S/1"), "key 'section[0].name': expected a name without commas");
    expect(terrain + release + kBase + dam + section_named("D_approach"),
           "key 'section[0].name': expected a name other than 'D_approach', which names check dam 'D''s own approach section");
    EXPECT_NO_THROW(parse_case(terrain + release + kBase + dam + section_named("S 1 (upper)"), test::sample("catchment/inline.toml")));
    expect(terrain + release + kBase + "[[section]]\nname = \"S0\"\nline = [[600190.0, 5100150.0], [600190.0, 5100150.0]]\n",
           "key 'section[0].line': expected a section line of some length");
    expect(terrain + release + kBase + "[monitors]\nprotected_zone = [[600200, 5100140], [600250, 5100140], [600200, 5100140]]\n",
           "key 'monitors.protected_zone': expected a polygon with an area");
    expect(terrain + release + kBase + "[maps]\nhigh_depth = 0.2\n",
           "key 'maps.high_depth': expected a threshold above the medium class's, or maps.medium_depth too (its default 0.5 is above 0.2)");
    // an approach section on the dam (loads.approach_distance under half its built thickness and
    // a spacing): refused; it read the flow over the crest
    expect(terrain + release + kBase + dam + "[loads]\napproach_distance = 2.0\n",
           "key 'loads.approach_distance': expected a distance beyond the upstream face of check dam 'D'");
    // a basin's floor_elevation as a layer attribute is read (it was not: depth was required), and
    // depth and floor_elevation both as attributes are refused (the floor was ignored)
    const std::string layer = (std::filesystem::temp_directory_path() / ("basin_" + std::to_string(::getpid()) + ".geojson")).string();
    const auto basin_layer = [&](const std::string& properties) {
        std::ofstream(layer) << R"({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32632"}},
            "features": [{"type": "Feature", "properties": {"name": "B", )" << properties << R"(}, "geometry":
            {"type": "Polygon", "coordinates": [[[600200, 5100130], [600240, 5100130], [600240, 5100170], [600200, 5100170], [600200, 5100130]]]}}]})";
        return terrain + release + kBase + "[[basin]]\nname = \"B\"\nfile = \"" + layer + "\"\n";
    };
    const CaseDefinition floor = parse_case(basin_layer(R"("floor_elevation": 1020.0)"), test::sample("catchment/inline.toml"));
    ASSERT_EQ(floor.terrain->structures.basins.size(), 1u);
    ASSERT_TRUE(floor.terrain->structures.basins[0].floor_elevation);
    EXPECT_NEAR(*floor.terrain->structures.basins[0].floor_elevation, 1020.0, 1e-12);
    expect(basin_layer(R"("floor_elevation": 1020.0, "depth": 2.0)"),
           "key 'basin[0].depth': expected either depth or floor_elevation, not both (inline or as attributes of");
    std::filesystem::remove(layer);
    // an inflow's inlet drawn along the dam's crest: the columns under the dam are left out, and named
    const std::string inflow = "[[inflow]]\nname = \"I\"\nline = [[600104, 5100120], [600104, 5100180]]\ndepth = 1.0\n"
                               "hydrograph = [[0.0, 10.0], [10.0, 10.0]]\n";
    const CaseDefinition on_dam = parse_case(terrain + release + kBase + dam + inflow, test::sample("catchment/inline.toml"));
    EXPECT_TRUE(std::any_of(on_dam.terrain->warnings.begin(), on_dam.terrain->warnings.end(), [](const std::string& w) {
        return w.find("key 'inflow[0]': ") != std::string::npos && w.find("columns lie under a structure") != std::string::npos;
    }));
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

// The torrent's release is 24 m x 12 m, 4 m deep: 1152 m3 asked for. At dp = 0.65 m its
// particle columns (those whose centres lie inside) cover less than the polygon, and the
// volume falls short by more than 2%: a warning names the key, both volumes and both areas.
// The same release given as volume = 1152 is met (within a particle per column): no warning.
TEST(TerrainCase, AReleaseTheLatticeCoversShortOfItsPolygonWarns) {
    const std::string path = test::sample("torrent/one_dam.toml");
    const std::string text = test::read_file(path);
    auto coverage = [&](const std::string& t) {
        const CaseDefinition c = parse_case(t, path);
        std::vector<std::string> w;
        for (const auto& x : c.terrain->warnings)
            if (x.find("the release realises") != std::string::npos) w.push_back(x);
        return std::make_pair(c.terrain->plan.realised_volume_m3, w);
    };
    const auto [realised, w] = coverage(text);
    ASSERT_GT(std::abs(realised / 1152.0 - 1), 0.02) << realised;  // the premise: the lattice misses more than 2%
    ASSERT_EQ(w.size(), 1u);
    for (const char* part : {"one_dam.toml: key 'release': the release realises", "of the 1152 m3 it asks for", "numerics.dp = 0.65 m",
                             "of the polygon's 288 m2; give volume = 1152 to keep the volume"})
        EXPECT_NE(w[0].find(part), std::string::npos) << part << " in: " << w[0];
    const auto at = text.find("depth = 4.0");
    ASSERT_NE(at, std::string::npos);
    std::string by_volume = text;
    by_volume.replace(at, std::string("depth = 4.0").size(), "volume = 1152.0");
    const auto [met, none] = coverage(by_volume);
    EXPECT_NEAR(met, 1152.0, 0.02 * 1152.0);
    EXPECT_TRUE(none.empty()) << none.front();
}

// Monitors drawn the wrong way round warn (case_file.hpp, plan_warnings()): on the torrent, whose
// thalweg runs down along +x at y = 5100075, a section drawn along the thalweg (0 deg from the
// fall line) and the flow path reversed (from the foot, uphill); a map threshold of 100 m (cm?)
// warns too (unit_warnings()). The sample as it is warns of none of them.
TEST(TerrainCase, MonitorsDrawnTheWrongWayRoundWarn) {
    const std::string path = test::sample("torrent/one_dam.toml");
    const std::string text = test::read_file(path);
    auto warnings = [&](const std::string& t, const std::vector<std::string>& overrides = {}) {
        const CaseDefinition c = parse_case(t, path, overrides);
        std::vector<std::string> w = plan_warnings(c);
        for (std::string& u : unit_warnings(c)) w.push_back(u);
        return w;
    };
    auto has = [](const std::vector<std::string>& w, const std::string& part) {
        return std::any_of(w.begin(), w.end(), [&](const std::string& x) { return x.find(part) != std::string::npos; });
    };
    const auto plain = warnings(text);
    EXPECT_FALSE(has(plain, "fall line") || has(plain, "uphill") || has(plain, "inundation_depth"));
    std::string along = text;
    const auto sec = along.find("file = \"sections.geojson\"");
    ASSERT_NE(sec, std::string::npos);
    along.replace(sec, std::string("file = \"sections.geojson\"").size(), "line = [[600010.0, 5100075.0], [600290.0, 5100075.0]]");
    EXPECT_TRUE(has(warnings(along), "runs 0 deg from the fall line at its middle")) << warnings(along).size();
    std::string reversed = text;
    const std::string fp = "flow_path = [[600000.0, 5100075.0], [600300.0, 5100075.0]]";
    const auto at = reversed.find(fp);
    ASSERT_NE(at, std::string::npos);
    reversed.replace(at, fp.size(), "flow_path = [[600300.0, 5100075.0], [600000.0, 5100075.0]]");
    EXPECT_TRUE(has(warnings(reversed), "key 'monitors.flow_path': it runs uphill"));
    EXPECT_TRUE(has(warnings(text, {"maps.inundation_depth=100.0"}), "key 'maps.inundation_depth' = 100 m: over 5 m it looks like cm"));
    EXPECT_FALSE(has(warnings(text, {"maps.inundation_depth=0.5"}), "inundation_depth"));
}

TEST(Dem, JacksboroReleaseExampleBuilds) {
    // the sample case on the real geographic DEM: reprojected, particles made, volume kept
    const CaseDefinition c = test::load_sample("jacksboro/release_example.toml");
    ASSERT_TRUE(c.terrain);
    EXPECT_NE(crs_label(c.terrain->dem.crs_wkt).find("EPSG:32616"), std::string::npos);
    EXPECT_NEAR(c.terrain->plan.realised_volume_m3, 100000.0, 2000.0);
    EXPECT_GT(c.terrain->terrain.particles, 100000u);
    // its 3-arcsecond cells (about 83 m once in UTM) are 20 spacings at dp = 4 m: the run warns
    // that the terrain is no finer than that; the catchment's 2 m cells at dp = 1 m do not
    auto coarse = [](const CaseDefinition& k) {
        return std::any_of(k.terrain->warnings.begin(), k.terrain->warnings.end(),
                           [](const std::string& w) { return w.find("key 'terrain.dem'") != std::string::npos && w.find("particle spacings") != std::string::npos; });
    };
    EXPECT_TRUE(coarse(c));
    EXPECT_FALSE(coarse(test::load_sample("catchment/one_dam.toml")));
}

// Inputs that used to pass silently or be blamed on the wrong thing (issue 16).
TEST(TerrainCaseErrors, GeometryAndMemoryAreCheckedBeforeAnythingIsBuilt) {
    const std::string terrain = "[terrain]\ndem = \"catchment.tif\"\naoi = [600000, 5100110, 600300, 5100190]\n";
    const std::string release = "[release]\nfile = \"release.geojson\"\ndepth = 3.0\n";
    auto expect = [&](const std::string& text, const std::string& needle) {
        const std::string e = case_error(text);
        EXPECT_NE(e.find(needle), std::string::npos) << "expected '" << needle << "' in: " << e;
    };
    // a bow-tie release: its edges cross at the middle (600110, 5100150)
    expect(terrain + "[release]\npolygon = [[600100, 5100140], [600120, 5100160], [600120, 5100140], [600100, 5100160]]\n"
                     "depth = 2\n" + kBase,
           "key 'release.polygon': expected a polygon whose boundary does not cross or touch itself; its outer ring does at "
           "map point (600110, 5100150)");
    // a release smaller than one particle (0.5 m3 at dp = 2 m: 8 m3 a particle): named, not "sound speed must be positive"
    expect(terrain + "[release]\nfile = \"release.geojson\"\nvolume = 0.5\n" + kBase, "key 'release': the release (0.5 m3");
    expect(terrain + "[release]\nfile = \"release.geojson\"\nvolume = 0.5\n" + kBase, "makes no particle at dp = 2 m");
    // an area of interest beyond the DEM is named as such, before the dam beyond it too
    expect("[terrain]\ndem = \"catchment.tif\"\naoi = [600000, 5100110, 609000, 5100190]\n" + release + kBase +
               "[[check_dam]]\nname = \"D\"\ncrest = [[608100, 5100120], [608100, 5100180]]\nheight = 8\n",
           "key 'terrain.aoi': expected an area of interest inside the DEM");
    // lon/lat coordinates on a DEM in metres get the hint to check the CRS
    expect("[terrain]\ndem = \"catchment.tif\"\naoi = [11.3, 46.0, 11.4, 46.1]\n" + release + kBase,
           "look like longitude and latitude in degrees");
    // the memory: 1 cm over 300 x 80 m is 2.4e8 columns
    try {
        parse_case(terrain + release + kBase + "", test::sample("catchment/inline.toml"), {"numerics.dp=0.01"}, nullptr,
                   4.0 * 1024 * 1024 * 1024);
        ADD_FAILURE() << "a 4 GiB limit accepted dp = 1 cm";
    } catch (const CaseError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("key 'numerics.dp': at dp = 0.01 m"), std::string::npos) << m;
        EXPECT_NE(m.find("2.4e+08 terrain columns"), std::string::npos) << m;
        EXPECT_NE(m.find("above the limit of 4 GiB"), std::string::npos) << m;
    }
    // a limit below what the DEM and the maps need at any dp: said so, not a dp of 1e60 m
    try {
        parse_case(terrain + release + kBase, test::sample("catchment/inline.toml"), {}, nullptr, 1000.0);
        ADD_FAILURE() << "a 1000-byte limit accepted the case";
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("at any dp (the DEM and the maps alone)"), std::string::npos) << e.what();
    }
    // maps on 5 cm cells over the 300 x 80 m area: 9.6e6 cells, about 1.7 GiB whatever dp is (the
    // estimate left them out: a run grew to 17 GB in its set-up)
    try {
        parse_case(terrain + release + kBase + "[maps]\ncell = 0.05\n", test::sample("catchment/inline.toml"), {"numerics.dp=2.0"},
                   nullptr, 1024.0 * 1024 * 1024);
        ADD_FAILURE() << "a 1 GiB limit accepted maps on 5 cm cells";
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("or a coarser maps.cell"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(parse_case(terrain + release + kBase + "[maps]\ncell = 0.5\n", test::sample("catchment/inline.toml"),
                               {"numerics.dp=2.0"}, nullptr, 1024.0 * 1024 * 1024));
}

// A case the solver refuses leaves no file behind in the run folder (the edited terrain and the
// structures layer were written before the solver was built).
TEST(TerrainCase, ARunTheSolverRefusesLeavesNoFiles) {
    CaseDefinition c = load_case(test::sample("catchment/one_dam.toml"), {"numerics.dp=2.0"});
    c.solver.sound_speed = 0.0;  // what a release of no particle used to give
    const std::string out = (std::filesystem::temp_directory_path() / "debrisflow_refused").string();
    std::filesystem::remove_all(out);
    EXPECT_THROW(run_case(c, test::quiet(out)), std::exception);
    std::size_t files = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(out))
        if (e.is_regular_file() && e.path().filename() != ".lock") ++files;
    EXPECT_EQ(files, 0u);
}

namespace {
// A depth raster (1 m cells, EPSG:32632 like the catchment DEM) holding a paraboloid mound of
// depth h0 (1 - r^2 / R^2) centred at (600055, 5100150): volume pi R^2 h0 / 2.
// In another CRS the mound is centred on the same ground point, given there as (cx, cy).
std::string write_mound(const std::string& name, double h0, double radius, const std::string& crs = "EPSG:32632",
                        double cx = 600055.0, double cy = 5100150.0) {
    Raster d;
    d.nx = d.ny = 40;
    d.dx = d.dy = 1.0;
    d.x0 = std::floor(cx) - 20.0;
    d.y0 = std::floor(cy) + 20.0;
    d.crs_wkt = crs_wkt_from(crs, "test");
    d.z.assign(40 * 40, Raster::nodata());
    for (int r = 0; r < d.ny; ++r)
        for (int c = 0; c < d.nx; ++c) {
            const double x = d.centre_x(c) - cx, y = d.centre_y(r) - cy;
            const double q = 1.0 - (x * x + y * y) / (radius * radius);
            if (q > 0) d.at(c, r) = h0 * q;
        }
    const std::string path = (std::filesystem::temp_directory_path() / name).string();
    write_geotiff(path, d, "release depth [m]");
    return path;
}
}  // namespace

// release.depth_raster: each column takes the raster's mean depth over its square, the counts
// dithered: the raster's volume (the paraboloid's, pi R^2 h0 / 2 = 471.2 m3 for R = 10 m,
// h0 = 3 m, within 1% on 1 m cells) is realised within one particle per column at dp = 1 m
// and dp = 2 m, and the mound keeps its shape (the tallest column is at the centre, h0 high to
// within one particle). Errors name the file and the key.
TEST(TerrainCase, AReleaseFromADepthRasterRealisesItsVolume) {
    const std::string terrain = "[terrain]\ndem = \"catchment.tif\"\naoi = [600000, 5100110, 600300, 5100190]\n";
    const std::string mound = write_mound("debrisflow_mound.tif", 3.0, 10.0);
    const double analytic = M_PI * 100.0 * 3.0 / 2.0;
    for (double dp : {1.0, 2.0}) {
        const CaseDefinition c = parse_case(terrain + "[release]\ndepth_raster = \"" + mound + "\"\n" + kBase,
                                            test::sample("catchment/inline.toml"), {"numerics.dp=" + std::to_string(dp)});
        const ReleasePlan& p = c.terrain->plan;
        EXPECT_NEAR(p.requested_volume_m3, analytic, 0.01 * analytic) << dp;
        EXPECT_LE(std::abs(p.realised_volume_m3 - p.requested_volume_m3), dp * dp * dp * static_cast<double>(p.columns)) << dp;
        EXPECT_NEAR(p.realised_volume_m3, p.requested_volume_m3, std::max(dp * dp * dp, 0.01 * analytic)) << dp;
        EXPECT_NEAR(p.max_height_m, 3.0, dp) << dp;
        EXPECT_NEAR(p.area_m2, M_PI * 100.0, 0.15 * M_PI * 100.0) << dp;  // the columns with depth
        ASSERT_FALSE(c.terrain->release.footprint.empty());
        std::cout << "dp " << dp << ": raster " << p.requested_volume_m3 << " m3, realised " << p.realised_volume_m3
                  << " m3 in " << p.columns << " columns, tallest " << p.max_height_m << " m\n";
    }
    // the same mound in the next UTM zone (EPSG:32633) is reprojected onto the DEM: the same
    // volume within 2% (the zones' scale factors differ by 1e-3 here; bilinear resampling)
    {
        OGRSpatialReference a, b;
        a.importFromEPSG(32632);
        b.importFromEPSG(32633);
        a.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        b.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        std::unique_ptr<OGRCoordinateTransformation> t(OGRCreateCoordinateTransformation(&a, &b));
        double x = 600055.0, y = 5100150.0;
        ASSERT_TRUE(t && t->Transform(1, &x, &y));
        const std::string other = write_mound("debrisflow_mound_32633.tif", 3.0, 10.0, "EPSG:32633", x, y);
        const CaseDefinition c = parse_case(terrain + "[release]\ndepth_raster = \"" + other + "\"\n" + kBase,
                                            test::sample("catchment/inline.toml"), {"numerics.dp=1.0"});
        EXPECT_NEAR(c.terrain->plan.requested_volume_m3, analytic, 0.02 * analytic);
        EXPECT_NEAR(c.terrain->plan.realised_volume_m3, analytic, 0.02 * analytic);
        std::cout << "from EPSG:32633 (centre " << x << ", " << y << "): raster " << c.terrain->plan.requested_volume_m3
                  << " m3, realised " << c.terrain->plan.realised_volume_m3 << " m3\n";
        // the same numbers declared in EPSG:32632 lie hundreds of km away: named, with the CRS hint
        const std::string missing = write_mound("debrisflow_mound_elsewhere.tif", 3.0, 10.0, "EPSG:32632", x, y);
        const std::string e = case_error(terrain + "[release]\ndepth_raster = \"" + missing + "\"\n" + kBase);
        EXPECT_NE(e.find("key 'release.depth_raster': expected a raster with depth > 0 inside the area of interest"),
                  std::string::npos) << e;
        EXPECT_NE(e.find("check the raster's CRS"), std::string::npos) << e;
    }
    // a NaN cell inside the mound (debris all round it) is read as none, with a warning naming it
    {
        Raster d = read_dem(mound);
        const int c0 = d.nx / 2, r0 = d.ny / 2;
        ASSERT_GT(d.at(c0, r0), 0.0);
        d.at(c0, r0) = std::numeric_limits<double>::quiet_NaN();
        const std::string hole = (std::filesystem::temp_directory_path() / "debrisflow_mound_hole.tif").string();
        write_geotiff(hole, d);
        const CaseDefinition c = parse_case(terrain + "[release]\ndepth_raster = \"" + hole + "\"\n" + kBase,
                                            test::sample("catchment/inline.toml"), {"numerics.dp=1.0"});
        EXPECT_TRUE(std::any_of(c.terrain->warnings.begin(), c.terrain->warnings.end(), [](const std::string& w) {
            return w.find("release.depth_raster: 1 nodata (or NaN) cell(s)") != std::string::npos;
        }));
        const CaseDefinition whole = parse_case(terrain + "[release]\ndepth_raster = \"" + mound + "\"\n" + kBase,
                                                test::sample("catchment/inline.toml"), {"numerics.dp=1.0"});
        EXPECT_FALSE(std::any_of(whole.terrain->warnings.begin(), whole.terrain->warnings.end(),
                                 [](const std::string& w) { return w.find("nodata (or NaN)") != std::string::npos; }));
    }
    // a negative depth, a depth together with the raster, a missing file
    {
        Raster d = read_dem(mound);
        d.at(20, 20) = -2.0;
        const std::string neg = (std::filesystem::temp_directory_path() / "debrisflow_mound_negative.tif").string();
        write_geotiff(neg, d);
        const std::string e = case_error(terrain + "[release]\ndepth_raster = \"" + neg + "\"\n" + kBase);
        EXPECT_NE(e.find("key 'release.depth_raster': expected depths in [0, 500] m"), std::string::npos) << e;
        EXPECT_NE(e.find("cell (column 20, row 20)"), std::string::npos) << e;
        EXPECT_NE(e.find("holds -2"), std::string::npos) << e;
    }
    EXPECT_NE(case_error(terrain + "[release]\ndepth_raster = \"" + mound + "\"\ndepth = 2\n" + kBase)
                  .find("key 'release.depth': expected either depth_raster or depth / volume"),
              std::string::npos);
    EXPECT_NE(case_error(terrain + "[release]\ndepth_raster = \"nothere.tif\"\n" + kBase).find("key 'release.depth_raster'"),
              std::string::npos);
    // clipped by a polygon: the half x < 600055
    const CaseDefinition half = parse_case(
        terrain + "[release]\ndepth_raster = \"" + mound + "\"\npolygon = [[600040, 5100130], [600055, 5100130], [600055, 5100170], [600040, 5100170]]\n" + kBase,
        test::sample("catchment/inline.toml"), {"numerics.dp=1.0"});
    EXPECT_NEAR(half.terrain->plan.requested_volume_m3, analytic / 2, 0.02 * analytic);
}

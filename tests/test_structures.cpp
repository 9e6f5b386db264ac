// structures/: check dams, platforms, retention basins on the synthetic catchment, and the
// errors of structure definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>

#include "debrisflow/core/particles.hpp"
#include "debrisflow/structures/footprint.hpp"
#include "debrisflow/structures/structures.hpp"
#include "debrisflow/terrain/synthetic_catchment.hpp"
#include "test_paths.hpp"

using namespace debrisflow;

namespace {

constexpr double X0 = 600000.0, Y0 = 5100150.0;  // west edge and valley axis of the sample catchment
constexpr double kDeg = M_PI / 180.0;
const CatchmentParams kP;

struct Scene {
    Raster dem, edited;
    std::vector<Polygon> aoi{rectangle(X0, Y0 - 60, X0 + 600, Y0 + 60)};
    ColumnGrid cols;
    ParticleSet ps;
    std::vector<BuiltStructure> built;
    double dp = 1.0, support = 2 * 1.73;
};

Scene build(const StructureSet& s) {
    Scene sc;
    sc.dem = synthetic_catchment(kP);
    validate_structures(s, sc.dem, sc.aoi, sc.dp, sc.support);
    sc.edited = sc.dem;
    sc.built = apply_terrain_edits(sc.edited, s);
    sc.cols = make_columns(sc.edited, sc.aoi, sc.dp);
    std::vector<std::uint8_t> blocked(sc.cols.ground.size(), 0);
    auto bodies = add_structure_bodies(sc.ps, sc.cols, sc.edited, sc.dem, s, 1, 2000.0, sc.support, blocked);
    sc.built.insert(sc.built.end(), bodies.begin(), bodies.end());
    return sc;
}

// particles of one body by column
std::map<std::pair<int, int>, std::vector<double>> columns_of(const Scene& sc, int body) {
    std::map<std::pair<int, int>, std::vector<double>> m;
    for (std::size_t i = 0; i < sc.ps.size(); ++i) {
        if (sc.ps.body[i] != body) continue;
        int a, b;
        sc.cols.column_of(sc.ps.x[i] + sc.cols.frame.ox, sc.ps.y[i] + sc.cols.frame.oy, a, b);
        m[{a, b}].push_back(sc.ps.z[i] + sc.cols.frame.oz);
    }
    return m;
}

CheckDam dam_at(double x, const std::string& name = "Dam") {
    CheckDam d;
    d.name = name;
    d.crest = {{X0 + x, Y0 - 30}, {X0 + x, Y0 + 30}};
    d.height = 8.0;
    d.thickness = 4.0;
    return d;
}

Platform platform_over(const std::string& name, const Polygon& area, std::optional<double> elevation) {
    Platform p;
    p.name = name;
    p.area = area;
    p.elevation = elevation;
    return p;
}

std::string error_of(const StructureSet& s, const std::vector<Polygon>& aoi) {
    try {
        validate_structures(s, synthetic_catchment(kP), aoi, 1.0, 3.46);
    } catch (const StructureError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(CheckDam, SpansTheChannelFromGroundToCrest) {
    StructureSet s;
    s.dams.push_back(dam_at(180.0));
    const Scene sc = build(s);
    ASSERT_EQ(sc.built.size(), 1u);
    const BuiltStructure& b = sc.built[0];
    const double thalweg = catchment_thalweg(kP, 180.0);
    // crest = lowest ground on the crest line + height. The DEM's cell centres nearest the
    // channel axis lie 1 m off it, 8 m (1/12)^2 = 0.056 m above the analytic thalweg.
    EXPECT_NEAR(b.crest_elevation, thalweg + 8.0 + 8.0 / 144.0, 0.01);
    // face: the parabolic channel (depth D = 8 m = the dam height, half-width 12 m) below the
    // crest: 2/3 x 24 m x 8 m = 128 m2
    EXPECT_NEAR(b.face_area_m2, 128.0, 0.02 * 128.0);
    std::printf("crest %.3f m (thalweg + 8 m + 0.056 m: %.3f m), face %.2f m2 (analytic 128)\n", b.crest_elevation,
                thalweg + 8.0 + 8.0 / 144.0, b.face_area_m2);
    EXPECT_NEAR(b.downstream[0], 1.0, 1e-9);  // the channel falls to +x
    const auto cols = columns_of(sc, b.body);
    // along the crest line, wherever the ground is below the crest, a column of the dam goes
    // from one dp above the ground to the crest (top within dp of it)
    int checked = 0;
    for (double y = -29.5; y <= 29.5; y += 1.0) {
        int a, bb;
        ASSERT_TRUE(sc.cols.column_of(X0 + 180.0 + 0.5, Y0 + y, a, bb));
        const double ground = sc.cols.ground[sc.cols.index(a, bb)];
        auto it = cols.find({a, bb});
        if (ground < b.crest_elevation - 1.0) {
            ASSERT_NE(it, cols.end()) << "gap in the dam at y = " << y;
            const double top = *std::max_element(it->second.begin(), it->second.end());
            const double bottom = *std::min_element(it->second.begin(), it->second.end());
            EXPECT_NEAR(top, b.crest_elevation, sc.dp);
            EXPECT_NEAR(bottom, ground + sc.dp, 1e-3);
            ++checked;
        } else {
            EXPECT_EQ(it, cols.end()) << "dam particles above the crest at y = " << y;
        }
    }
    EXPECT_GT(checked, 15);
    // the dam is at least the kernel support thick across the flow
    std::set<int> across;
    for (const auto& [ab, zs] : cols) across.insert(ab.first);
    EXPECT_GE(static_cast<double>(across.size()) * sc.dp, sc.support - 1e-9);
}

TEST(CheckDam, SlitLowersTheCrestOverItsWidth) {
    StructureSet s;
    CheckDam d = dam_at(330.0);
    d.slit_width = 4.0;
    d.slit_depth = 3.0;
    s.dams.push_back(d);
    const Scene sc = build(s);
    const BuiltStructure& b = sc.built[0];
    EXPECT_NEAR(b.face_area_m2, 128.0 - 4.0 * 3.0, 0.02 * 128.0);
    const auto cols = columns_of(sc, b.body);
    int a, bb;
    sc.cols.column_of(X0 + 330.5, Y0 + 0.5, a, bb);
    const auto& zs = cols.at({a, bb});
    EXPECT_NEAR(*std::max_element(zs.begin(), zs.end()), b.crest_elevation - 3.0, sc.dp);
}

// Without direction_deg a tilted platform falls along the mean fall of the ground under it: on
// the synthetic channel, symmetric about its thalweg (y = Y0) and falling due east, that is east,
// not across. The mean of the sampler's gradients at the cell centres (one-sided differences)
// tilted it to an azimuth of 76 deg here (49 deg on the torrent's platform); the plane fitted to
// the ground by least squares gives 90.
TEST(Platform, WithoutADirectionItFallsAlongTheGroundsMeanFall) {
    StructureSet s;
    Platform q = platform_over("Default", rectangle(X0 + 262, Y0 - 12, X0 + 302, Y0 + 12), std::nullopt);
    q.slope_deg = 10.0;
    s.platforms.push_back(q);
    const Scene sc = build(s);
    int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
    ASSERT_TRUE(sc.edited.cell_of(X0 + 270, Y0 - 8, c0, r0));
    ASSERT_TRUE(sc.edited.cell_of(X0 + 294, Y0 + 8, c1, r1));
    const double along = (sc.edited.at(c0, r0) - sc.edited.at(c1, r0)) / (sc.edited.centre_x(c1) - sc.edited.centre_x(c0));
    const double across = (sc.edited.at(c0, r0) - sc.edited.at(c0, r1)) / (sc.edited.centre_y(r0) - sc.edited.centre_y(r1));
    EXPECT_NEAR(std::atan(along) / kDeg, 10.0, 1e-6);  // falls east at its slope
    EXPECT_NEAR(across, 0.0, 1e-9);                    // level across the channel
}

TEST(Platform, FlatAtItsTargetOrAtItsSlope) {
    StructureSet s;
    const Platform p = platform_over("Flat", rectangle(X0 + 262, Y0 - 12, X0 + 302, Y0 + 12), 1090.0);
    s.platforms.push_back(p);
    Platform q = platform_over("Tilted", rectangle(X0 + 500, Y0 - 20, X0 + 560, Y0 + 20), std::nullopt);
    q.slope_deg = 3.0;
    q.direction_deg = 90.0;  // falls to the east
    s.platforms.push_back(q);
    const Scene sc = build(s);
    double worst = 0;
    int n = 0;
    for (int r = 0; r < sc.edited.ny; ++r)
        for (int c = 0; c < sc.edited.nx; ++c)
            if (p.area.contains(sc.edited.centre_x(c), sc.edited.centre_y(r))) {
                worst = std::max(worst, std::abs(sc.edited.at(c, r) - 1090.0));
                ++n;
            }
    EXPECT_GT(n, 100);
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(sc.built[0].cut_m3, 0.0);
    EXPECT_GT(sc.built[0].fill_m3, 0.0);
    // the tilted platform: slope along x between two cells inside it, none across
    int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
    ASSERT_TRUE(sc.edited.cell_of(X0 + 510, Y0, c0, r0));
    ASSERT_TRUE(sc.edited.cell_of(X0 + 550, Y0 + 10, c1, r1));
    const double sx = (sc.edited.at(c0, r0) - sc.edited.at(c1, r0)) / (sc.edited.centre_x(c1) - sc.edited.centre_x(c0));
    EXPECT_NEAR(std::atan(sx) / kDeg, 3.0, 1e-6);
    EXPECT_NEAR(sc.edited.at(c1, r1), sc.edited.at(c1, r0), 1e-9);
    // terrain particles on the flat platform lie at its elevation
    for (int b = 0; b < sc.cols.nj; ++b)
        for (int a = 0; a < sc.cols.ni; ++a) {
            const double x = sc.cols.map_x(a), y = sc.cols.map_y(b);
            if (x > X0 + 266 && x < X0 + 298 && std::abs(y - Y0) < 8) {
                EXPECT_NEAR(sc.cols.ground[sc.cols.index(a, b)], 1090.0, 1e-6);
            }
        }
}

TEST(Basin, FloorAndWallHeights) {
    StructureSet s;
    Basin bs;
    bs.name = "Basin";
    bs.area = rectangle(X0 + 480, Y0 - 25, X0 + 540, Y0 + 25);  // edges: 0 south, 1 east, 2 north, 3 west
    bs.depth = 2.0;
    bs.wall_height = 3.0;
    bs.wall_thickness = 2.0;
    bs.open_edges = {3};
    s.basins.push_back(bs);
    const Scene sc = build(s);
    // floor: the lowest original ground inside minus the depth, flat
    double lowest = 1e300;
    for (int r = 0; r < sc.dem.ny; ++r)
        for (int c = 0; c < sc.dem.nx; ++c)
            if (bs.area.contains(sc.dem.centre_x(c), sc.dem.centre_y(r))) lowest = std::min(lowest, sc.dem.at(c, r));
    const double floor = lowest - 2.0;
    int a, b;
    sc.cols.column_of(X0 + 510.5, Y0 + 0.5, a, b);
    EXPECT_NEAR(sc.cols.ground[sc.cols.index(a, b)], floor, 1e-6);
    // the wall along the downstream (east) edge: top = original ground + 3 m
    const BuiltStructure* wall = nullptr;
    for (const auto& x : sc.built)
        if (x.type == "basin" && x.body >= 0) wall = &x;
    ASSERT_NE(wall, nullptr);
    const auto cols = columns_of(sc, wall->body);
    for (double y : {-15.5, 0.5, 15.5}) {
        sc.cols.column_of(X0 + 540.5, Y0 + y, a, b);
        auto it = cols.find({a, b});
        ASSERT_NE(it, cols.end()) << "no wall at y = " << y;
        const double top = *std::max_element(it->second.begin(), it->second.end());
        EXPECT_NEAR(top, sc.dem.sample(sc.cols.map_x(a), sc.cols.map_y(b)).value + 3.0, sc.dp);
    }
    // the open (west) edge has no wall
    sc.cols.column_of(X0 + 480.5, Y0 + 0.5, a, b);
    EXPECT_EQ(cols.count({a, b}), 0u);
}

TEST(StructureErrors, NameTheStructure) {
    const std::vector<Polygon> aoi{rectangle(X0, Y0 - 60, X0 + 600, Y0 + 60)};
    StructureSet outside;
    CheckDam far = dam_at(0.0, "FarDam");
    far.crest = {{X0 + 5000, Y0}, {X0 + 5050, Y0}};
    outside.dams.push_back(far);
    EXPECT_NE(error_of(outside, aoi).find("check dam 'FarDam': it does not touch the DEM"), std::string::npos)
        << error_of(outside, aoi);

    StructureSet crossing;
    CheckDam wide = dam_at(200.0, "WideDam");
    wide.crest = {{X0 + 200, Y0 - 80}, {X0 + 200, Y0 + 30}};
    crossing.dams.push_back(wide);
    EXPECT_NE(error_of(crossing, aoi).find("'WideDam': its footprint"), std::string::npos) << error_of(crossing, aoi);
    EXPECT_NE(error_of(crossing, aoi).find("area of interest"), std::string::npos);

    StructureSet overlap;
    overlap.dams.push_back(dam_at(200.0, "A"));
    overlap.dams.push_back(dam_at(202.0, "B"));
    EXPECT_NE(error_of(overlap, aoi).find("check dam 'A': it overlaps check dam 'B'"), std::string::npos)
        << error_of(overlap, aoi);
    EXPECT_NE(error_of(overlap, aoi).find("check or run the matrix file"), std::string::npos);  // a matrix's base

    StructureSet bowtie;
    Platform p;
    p.name = "Bowtie";
    p.area.outer = {{X0 + 100, Y0}, {X0 + 120, Y0 + 10}, {X0 + 120, Y0}, {X0 + 100, Y0 + 10}};
    bowtie.platforms.push_back(p);
    EXPECT_NE(error_of(bowtie, aoi).find("platform 'Bowtie': the polygon is not simple"), std::string::npos);

    StructureSet edge;
    Basin b;
    b.name = "B1";
    b.area = rectangle(X0 + 480, Y0 - 25, X0 + 540, Y0 + 25);
    b.depth = 1;
    b.open_edges = {7};
    edge.basins.push_back(b);
    EXPECT_NE(error_of(edge, aoi).find("retention basin 'B1': open edge 7 does not exist"), std::string::npos);
    edge.basins[0].open_edges = {1, 1};
    EXPECT_NE(error_of(edge, aoi).find("retention basin 'B1': open edge 1 is listed twice"), std::string::npos) << error_of(edge, aoi);
    edge.basins[0].open_edges = {0, 1, 2, 3};
    edge.basins[0].wall_height = 2.0;
    EXPECT_NE(error_of(edge, aoi).find("every rim edge is open, so no wall is built"), std::string::npos) << error_of(edge, aoi);

    StructureSet unnamed;
    unnamed.dams.push_back(dam_at(100.0, ""));
    EXPECT_NE(error_of(unnamed, aoi).find("needs a name"), std::string::npos);

    // a slit as wide as the 60 m crest or deeper than the 8 m dam: the values in the message
    StructureSet slit;
    slit.dams.push_back(dam_at(100.0, "Slit"));
    slit.dams.back().slit_width = 60.0;
    slit.dams.back().slit_depth = 2.0;
    EXPECT_NE(error_of(slit, aoi).find("check dam 'Slit': slit_width must be shorter than the crest: slit_width = 60 m, crest 60 m long"),
              std::string::npos)
        << error_of(slit, aoi);
    slit.dams.back().slit_width = 4.0;
    slit.dams.back().slit_depth = 10.0;
    EXPECT_NE(error_of(slit, aoi).find("slit_depth must lie in [0, height]: slit_depth = 10 m, height = 8 m"), std::string::npos)
        << error_of(slit, aoi);

    // a crest drawn up and back down the same line (its face would count twice), and a slit
    // centred off the crest line: refused
    StructureSet folded;
    folded.dams.push_back(dam_at(100.0, "Folded"));
    folded.dams.back().crest = {{X0 + 100, Y0 - 30}, {X0 + 100, Y0 + 30}, {X0 + 100, Y0 - 10}};
    EXPECT_NE(error_of(folded, aoi).find("check dam 'Folded': the crest line folds back on itself"), std::string::npos)
        << error_of(folded, aoi);
    folded.dams.back().crest = {{X0 + 100, Y0 - 30}, {X0 + 100, Y0}, {X0 + 110, Y0 + 10}};  // a bend is no fold
    EXPECT_EQ(error_of(folded, aoi), "");
    StructureSet off;
    off.dams.push_back(dam_at(100.0, "Off"));
    off.dams.back().slit_width = 4.0;
    off.dams.back().slit_depth = 2.0;
    off.dams.back().slit_centre = Point2{X0 + 400, Y0};
    EXPECT_NE(error_of(off, aoi).find("check dam 'Off': slit_centre must lie on the crest line: it is 300 m from it"), std::string::npos)
        << error_of(off, aoi);

    // a 1 m thick dam 0.5 m inside the area's east edge fits as asked, but is built the kernel
    // support thick (4 m at dp = 1 m) and crosses it: the message says why
    StructureSet thin;
    thin.dams.push_back(dam_at(599.0, "Thin"));
    thin.dams.back().crest = {{X0 + 599.0, Y0 - 30}, {X0 + 599.0, Y0 + 30}};
    thin.dams.back().thickness = 1.0;
    EXPECT_NE(error_of(thin, aoi).find("(built 4 m thick, the kernel support at numerics.dp = 1 m, instead of 1 m: a smaller dp narrows it) "
                                       "crosses the boundary of the area of interest"),
              std::string::npos)
        << error_of(thin, aoi);
}

// Earthworks that cannot be meant warn, naming the ground: a platform at elevation 5 m (a height
// taken for an elevation) cuts over 1000 m; a basin floor above the ground inside it fills; a
// slit narrower than two spacings is built of whole columns. Ordinary ones do not.
TEST(Structures, EarthworksAndSlitsThatCannotBeMeantWarn) {
    auto warnings_of = [](const StructureSet& s) {
        std::vector<std::string> w;
        for (const auto& b : build(s).built) w.insert(w.end(), b.warnings.begin(), b.warnings.end());
        return w;
    };
    auto has = [](const std::vector<std::string>& w, const std::string& text) {
        return std::any_of(w.begin(), w.end(), [&](const std::string& x) { return x.find(text) != std::string::npos; });
    };
    StructureSet deep;
    deep.platforms.push_back(platform_over("P", rectangle(X0 + 400, Y0 - 20, X0 + 440, Y0 + 20), 5.0));
    const auto w = warnings_of(deep);
    EXPECT_TRUE(has(w, "platform 'P': it cuts up to")) << (w.empty() ? "" : w[0]);
    EXPECT_TRUE(has(w, "not heights above the ground"));
    StructureSet flat = deep;
    flat.platforms[0].elevation.reset();  // a platform on the mean ground at 0 deg: a few metres
    flat.platforms[0].slope_deg = 0.0;
    EXPECT_FALSE(has(warnings_of(flat), "it cuts up to"));
    StructureSet raised;
    Basin b;
    b.name = "B";
    b.area = rectangle(X0 + 480, Y0 - 25, X0 + 540, Y0 + 25);
    b.floor_elevation = build(StructureSet{}).dem.sample(X0 + 510, Y0).value + 20.0;
    raised.basins.push_back(b);
    EXPECT_TRUE(has(warnings_of(raised), "retention basin 'B': floor_elevation")) << warnings_of(raised).size();
    StructureSet narrow;
    narrow.dams.push_back(dam_at(200.0, "Narrow"));
    narrow.dams.back().slit_width = 1.5;  // at dp = 1 m
    narrow.dams.back().slit_depth = 2.0;
    EXPECT_TRUE(has(warnings_of(narrow), "check dam 'Narrow': slit_width = 1.5 m is under two particle spacings"));
    narrow.dams.back().slit_width = 4.0;
    EXPECT_FALSE(has(warnings_of(narrow), "slit_width"));
}

// A dam lower than two particle spacings is built and warned about: its face and loads are not
// resolved (dp = 1 m here: 1.5 m high warns, 2 m does not).
TEST(CheckDam, ADamLowerThanTwoSpacingsWarns) {
    auto warnings_of = [](double height) {
        StructureSet s;
        s.dams.push_back(dam_at(200.0, "Low"));
        s.dams.back().height = height;
        std::vector<std::string> w;
        for (const auto& b : build(s).built)
            for (const auto& x : b.warnings)
                if (x.find("high, under two particle spacings") != std::string::npos) w.push_back(x);
        return w;
    };
    const auto low = warnings_of(1.5);
    ASSERT_EQ(low.size(), 1u);
    EXPECT_NE(low[0].find("check dam 'Low': 1.5 m high, under two particle spacings (numerics.dp = 1 m)"), std::string::npos) << low[0];
    EXPECT_NE(low[0].find("use dp <= 0.375 m"), std::string::npos) << low[0];
    EXPECT_TRUE(warnings_of(2.0).empty());
}

TEST(CheckDam, SameGeometryGivesTheSameParticlesInEveryScenario) {
    // Dam1 alone, and Dam1 with a basin and a platform elsewhere: identical dam particles
    StructureSet alone, with_others;
    alone.dams.push_back(dam_at(180.0, "Dam1"));
    with_others.dams.push_back(dam_at(180.0, "Dam1"));
    Basin bs;
    bs.name = "Basin";
    bs.area = rectangle(X0 + 480, Y0 - 25, X0 + 540, Y0 + 25);
    bs.depth = 2.0;
    bs.wall_height = 3.0;
    with_others.basins.push_back(bs);
    Platform p;
    p.name = "Platform";
    p.area = rectangle(X0 + 262, Y0 - 12, X0 + 302, Y0 + 12);
    with_others.platforms.push_back(p);
    const Scene a = build(alone), b = build(with_others);
    auto dam_points = [](const Scene& sc) {
        std::vector<std::array<double, 3>> pts;
        for (std::size_t i = 0; i < sc.ps.size(); ++i)
            if (sc.ps.body[i] == 1)
                pts.push_back({sc.ps.x[i] + sc.cols.frame.ox, sc.ps.y[i] + sc.cols.frame.oy, sc.ps.z[i] + sc.cols.frame.oz});
        std::sort(pts.begin(), pts.end());
        return pts;
    };
    const auto pa = dam_points(a), pb = dam_points(b);
    ASSERT_EQ(pa.size(), pb.size());
    ASSERT_FALSE(pa.empty());
    double worst = 0;
    for (std::size_t k = 0; k < pa.size(); ++k)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(pa[k][c] - pb[k][c]));
    EXPECT_LT(worst, 1e-3);  // single-precision local coordinates
}

#include "debrisflow/scenarios/case_file.hpp"

#include "debrisflow/core/equation_of_state_tait.hpp"
#include "debrisflow/core/hydrostatic_start.hpp"
#include "debrisflow/scenarios/memory_limit.hpp"
#include "debrisflow/structures/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "../fnv1a.hpp"
#include "monitor_spec_toml.hpp"
#include "terrain_scene.hpp"
#include "toml_section.hpp"

namespace debrisflow {

namespace {

double gravity_norm(const SolverConfig& cfg) {
    const auto& gv = cfg.gravity;
    return std::sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
}

Box read_box(Section& s, const std::string& file) {
    Box b;
    b.lo = s.vec3("min", nullptr, "m");
    b.hi = s.vec3("max", nullptr, "m");
    for (int a = 0; a < 3; ++a)
        if (!(b.hi[a] > b.lo[a]))
            throw CaseError(file + ": key '" + s.path("max") + "': expected max > min on every axis (axis " +
                            std::string(1, "xyz"[a]) + ")");
    return b;
}

// The particles a box case makes at spacing dp, counted from the boxes (upper bounds: overlaps
// are counted twice), before any is built.
ParticleCounts box_case_counts(const CaseDefinition& c, double dp) {
    ParticleCounts n;
    const auto sites = [dp](const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
        double v = 1.0;
        for (int a = 0; a < 3; ++a) v *= std::max(0.0, std::floor((hi[a] - lo[a]) / dp + 1e-6));
        return v;
    };
    for (const FluidBlock& f : c.fluids) n.fluid += sites(f.box.lo, f.box.hi);
    for (const WallBlock& w : c.walls) {
        if (w.type == WallBlock::Type::Box) {
            n.boundary += sites(w.box.lo, w.box.hi);
            continue;
        }
        std::array<double, 3> lo = w.box.lo, hi = w.box.hi;  // the tank's outer box
        for (int a = 0; a < 3; ++a) {
            lo[a] -= w.layers * dp;
            hi[a] += w.layers * dp;
        }
        n.boundary += std::max(0.0, sites(lo, hi) - sites(w.box.lo, w.box.hi));
    }
    return n;
}

// The particle builder tells lattice sites apart by 21 bits of index per axis (claim()): a box
// case must span fewer than 2^21 spacings along each axis.
void check_box_lattice(const CaseDefinition& c) {
    const Domain& d = c.solver.domain;
    for (int a = 0; a < 3; ++a)
        if (d.length(a) / c.solver.dp >= double(1 << 21))
            throw CaseError(c.source + ": key 'numerics.dp': the domain spans " + Section::fmt(d.length(a) / c.solver.dp) +
                            " spacings along " + std::string(1, "xyz"[a]) + "; expected fewer than " +
                            std::to_string(1 << 21) + " (dp >= " + Section::fmt(d.length(a) / double(1 << 21)) + " m)");
}

bool inside_domain(const Box& b, const Domain& d) {
    for (int a = 0; a < 3; ++a)
        if (b.lo[a] < d.lo[a] - 1e-12 || b.hi[a] > d.hi[a] + 1e-12) return false;
    return true;
}

}  // namespace

std::vector<std::string> CaseDefinition::body_names() const {
    if (terrain) return terrain->body_names;
    std::vector<std::string> names;
    for (const auto& w : walls)
        if (std::find(names.begin(), names.end(), w.name) == names.end()) names.push_back(w.name);
    return names;
}

MonitorContext CaseDefinition::monitor_context() const {
    return {solver, monitors, output.interval, output.end_time, body_names(), terrain};
}

namespace {

// Removes the named structures ([[check_dam]], [[platform]], [[basin]]; the structures a scenario
// matrix group leaves out) and the pressure points on them.
void drop_structures(toml::table& root, const std::vector<std::string>& drop, const std::string& file) {
    std::set<std::string> found;
    for (const char* kind : {"check_dam", "platform", "basin"}) {
        toml::array* a = root[kind].as_array();
        if (!a) continue;
        for (std::size_t k = a->size(); k-- > 0;) {
            const toml::table* t = a->get(k)->as_table();
            const std::string name = t ? t->get("name") && t->get("name")->value<std::string>() ? *t->get("name")->value<std::string>() : "" : "";
            if (std::find(drop.begin(), drop.end(), name) == drop.end()) continue;
            found.insert(name);
            a->erase(a->begin() + static_cast<std::ptrdiff_t>(k));
        }
        if (a->empty()) root.erase(kind);
    }
    for (const auto& n : drop)
        if (!found.count(n)) throw CaseError(file + ": the matrix names structure '" + n + "', which this scenario does not define");
    if (toml::array* a = root["pressure_point"].as_array()) {
        for (std::size_t k = a->size(); k-- > 0;) {
            const toml::table* t = a->get(k)->as_table();
            const auto s = t && t->get("structure") ? t->get("structure")->value<std::string>() : std::nullopt;
            if (s && found.count(*s)) a->erase(a->begin() + static_cast<std::ptrdiff_t>(k));
        }
        if (a->empty()) root.erase("pressure_point");
    }
}

// An override names where it came from: the command line's --set, or a matrix's set or sweep.
std::string override_label(const std::string& o) { return "override '" + o + "' (--set, or a matrix's set or sweep)"; }

}  // namespace

namespace {

namespace fs = std::filesystem;

// Every string value of the case that names a file next to it (or an absolute one).
std::set<std::string> named_files(const toml::table& root, const std::string& file) {
    std::set<std::string> files;
    std::function<void(const toml::node&)> walk = [&](const toml::node& n) {
        if (const auto* t = n.as_table())
            for (const auto& [k, v] : *t) walk(v);
        else if (const auto* a = n.as_array())
            for (const auto& v : *a) walk(v);
        else if (const auto* str = n.as_string()) {
            const fs::path p(str->get());
            if (p.empty()) return;
            std::error_code ec;
            const fs::path full = p.is_absolute() ? p : fs::path(file).parent_path() / p;
            if (fs::is_regular_file(full, ec)) files.insert(full.lexically_normal().string());
        }
    };
    walk(root);
    return files;
}

// The case's tables as parsed (so comments and layout do not count) and the bytes of the files
// it names (named_files()): a hash in hex.
std::string inputs_fingerprint(const toml::table& root, const std::set<std::string>& files) {
    Fnv1a f;
    std::ostringstream text;
    text << root;
    f.add(text.str());
    std::vector<char> buf(1 << 16);
    for (const auto& path : files) {
        f.add(fs::path(path).filename().string());
        std::ifstream in(path, std::ios::binary);
        while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0)
            f.add(buf.data(), static_cast<std::size_t>(in.gcount()));
    }
    return f.hex();
}

}  // namespace

namespace {
CaseDefinition parse_case_tables(const std::string& text, const std::string& file, const std::vector<std::string>& overrides,
                                 const std::vector<std::string>* without, double max_memory_bytes);
}  // namespace

// An error about a key an override set says so: the value is not the file's.
CaseDefinition parse_case(const std::string& text, const std::string& file, const std::vector<std::string>& overrides,
                          const std::vector<std::string>* without, double max_memory_bytes) {
    try {
        return parse_case_tables(text, file, overrides, without, max_memory_bytes);
    } catch (const CaseError& e) {
        const std::string what = e.what();
        for (auto o = overrides.rbegin(); o != overrides.rend(); ++o) {  // the last one of a key is the one in force
            if (what.find("key '" + override_key(*o) + "'") != std::string::npos && what.find("override '") == std::string::npos)
                throw CaseError(what + " (the value comes from " + override_label(*o) + ")");
        }
        throw;
    }
}

namespace {
CaseDefinition parse_case_tables(const std::string& text, const std::string& file, const std::vector<std::string>& overrides,
                                 const std::vector<std::string>* without, double max_memory_bytes) {
    toml::table root = parse_toml(text, file);
    for (const std::string& o : overrides) {
        const auto eq = o.find('='), dot = o.find('.');
        if (eq == std::string::npos || dot == std::string::npos || dot > eq)
            throw CaseError(override_label(o) + ": expected table.key=value, e.g. numerics.dp=0.01");
        const std::string table = o.substr(0, dot), key = o.substr(dot + 1, eq - dot - 1);
        toml::table value;
        try {
            value = toml::parse("v = " + o.substr(eq + 1));
        } catch (const toml::parse_error& e) {
            throw CaseError(override_label(o) + ": the value is not a TOML value (strings need quotes)");
        }
        // a single table the file leaves out is made (its keys are checked like any); arrays of
        // tables ([[fluid]], [[check_dam]], ...) and unknown tables are not
        static const std::set<std::string> single = {"case",    "physics",  "material", "sound", "numerics", "output",
                                                     "monitors", "maps", "loads",    "basal_friction"};
        if (!root.contains(table) && single.count(table)) root.insert(table, toml::table{});
        if (const std::string base = table.substr(0, table.find('[')); root[base].as_array())  // check_dam, check_dam[0]
            throw CaseError(override_label(o) + ": [[" + base + "]] is an array of tables (one per " + base +
                            "), which an override cannot address; edit the case file, or give the value in the structure's layer");
        toml::table* t = root[table].as_table();
        if (!t) throw CaseError(override_label(o) + ": " + file + " has no table [" + table + "]");
        t->insert_or_assign(key, *value.get("v"));
    }
    if (without) drop_structures(root, *without, file);
    static const std::set<std::string> tables = {"case",  "domain", "physics", "material", "sound",     "numerics",
                                                 "fluid", "wall",   "output",  "terrain",  "release",   "check_dam",
                                                 "platform", "basin", "monitors", "section", "pressure_point", "maps", "loads",
                                                 "basal_friction", "surge", "inflow"};
    for (const auto& [k, v] : root)
        if (!tables.count(std::string(k.str())))
            throw CaseError(file + ": unknown key '" + std::string(k.str()) +
                            "' (known tables: case, domain, physics, material, sound, numerics, fluid, wall, output, "
                            "terrain, release, check_dam, platform, basin, monitors, section, pressure_point, maps, loads, "
                            "basal_friction, surge, inflow)");
    const bool on_terrain = root.contains("terrain");
    if (root.empty())
        throw CaseError(file + ": the file holds no table: expected a case file (TOML) with [terrain] (a terrain case) "
                        "or [domain] (a box case), [material], [numerics] and [output] (docs/case-file.md)");
    if (!on_terrain && !root.contains("domain"))
        throw CaseError(file + ": missing table [terrain] (a terrain case: a DEM and a release) or [domain] (a box "
                        "case: its extent)");
    if (on_terrain)
        for (const char* t : {"domain", "fluid", "wall"})
            if (root.contains(t))
                throw CaseError(file + ": key '" + t + "': not allowed in a terrain case (the domain comes from the area of "
                                "interest, the fluid from [release], the walls from the structures)");
    if (!on_terrain)
        for (const char* t : {"release", "surge", "inflow", "check_dam", "platform", "basin"})
            if (root.contains(t)) throw CaseError(file + ": key '" + t + "': needs a [terrain] table");

    CaseDefinition c;
    c.source = file;
    c.overrides = overrides;
    const std::set<std::string> files = named_files(root, file);
    c.inputs_fingerprint = inputs_fingerprint(root, files);
    for (const auto& f : files) c.input_files.push_back(fs::absolute(f).lexically_normal().string());
    c.input_files.push_back(fs::absolute(file).lexically_normal().string());
    SolverConfig& cfg = c.solver;

    Section cs = section(root, "case", file, false);
    c.name = cs.string_or("name", "case", {});
    cs.reject_unknown();

    Section dom = section(root, "domain", file, !on_terrain);
    if (on_terrain) cfg.domain.hi = {kInf, kInf, kInf};
    else cfg.domain.lo = dom.vec3("min", nullptr, "m");
    if (!on_terrain) cfg.domain.hi = dom.vec3("max", nullptr, "m");
    for (int a = 0; a < 3; ++a)
        if (!(cfg.domain.hi[a] > cfg.domain.lo[a]))
            throw CaseError(file + ": key 'domain.max': expected max > min on every axis");
    for (const auto& ax : dom.strings("periodic", {"x", "y", "z"}, {})) cfg.domain.periodic[ax[0] - 'x'] = true;
    // open boundaries: fluid leaving the box is removed and counted as outflow (else: unstable)
    if (!on_terrain) cfg.domain.outflow = dom.boolean_or("outflow", false);
    dom.reject_unknown();

    Section phys = section(root, "physics", file, false);
    const std::array<double, 3> g_default{0.0, 0.0, -9.81};
    if (phys.has("slope_deg")) {  // an inclined flume: gravity tilted about y, the bed along +x downhill
        if (phys.has("gravity")) phys.fail("slope_deg", "either slope_deg or gravity, not both");
        const double a = phys.number("slope_deg", 0.0, 89.0, "deg") * M_PI / 180.0;
        cfg.gravity = {9.81 * std::sin(a), 0.0, -9.81 * std::cos(a)};
    } else {
        cfg.gravity = phys.vec3("gravity", &g_default, "m/s2");
    }
    phys.reject_unknown();
    const double g = gravity_norm(cfg);
    if (g > 100.0) throw CaseError(file + ": key 'physics.gravity': expected |g| <= 100 m/s2 (units are m/s2)");
    if (on_terrain && (cfg.gravity[0] != 0.0 || cfg.gravity[1] != 0.0 || !(cfg.gravity[2] < 0.0)))
        throw CaseError(file + ": key 'physics.gravity': expected [0, 0, -g] on terrain (the DEM gives the slopes)");

    Section num = section(root, "numerics", file, true);
    cfg.dp = num.number("dp", 0.0, kInf, "m", nullptr, true);
    cfg.numerics.kernel = kernel_from_name(num.string_or("kernel", "wendland", kernels().names()));
    // below 1.2 the support (2.4 dp) holds under about 60 lattice neighbours (at 0.5 none at all)
    cfg.numerics.coef_h = num.number_or("coef_h", 1.73, 1.2, 4.0, "");
    cfg.numerics.diffusion =
        density_diffusion_from_name(num.string_or("density_diffusion", "fourtakas", density_diffusions().names()));
    cfg.numerics.delta = num.number_or("delta", 0.1, 0.0, 1.0, "");
    cfg.numerics.artificial_viscosity = num.number_or("artificial_viscosity", 0.0, 0.0, 10.0, "");
    cfg.numerics.artificial_stress = num.number_or("artificial_stress", 0.0, 0.0, 1.0, "");
    cfg.numerics.cfl = num.number_or("cfl", 0.2, 0.0, 1.0, "", true);
    cfg.numerics.viscous_number = num.number_or("viscous_number", 0.125, 0.0, 1.0, "", true);
    cfg.numerics.viscous_limit =
        viscous_limits().from_name(num.string_or("viscous_limit", "rate_dependent", viscous_limits().names()));
    cfg.numerics.viscous_integration = viscous_integrations().from_name(
        num.string_or("viscous_integration", "explicit", viscous_integrations().names()));
    cfg.numerics.viscous_tolerance = num.number_or("viscous_tolerance", 1e-4, 0.0, 0.1, "", true);
    cfg.numerics.viscous_max_iterations = num.integer_or("viscous_max_iterations", 200, 1, 100000);
    cfg.numerics.integrator = integrators().from_name(num.string_or("integrator", "symplectic", integrators().names()));
    cfg.numerics.boundary = boundary_models().from_name(num.string_or("boundary", "dbc", boundary_models().names()));
    cfg.numerics.wall_velocity =
        wall_velocities().from_name(num.string_or("wall_velocity", "at_rest", wall_velocities().names()));
    if (cfg.numerics.wall_velocity == WallVelocity::Mirrored && cfg.numerics.viscous_integration != ViscousIntegration::Implicit)
        throw CaseError(file + ": key 'numerics.wall_velocity': \"mirrored\" needs numerics.viscous_integration = "
                        "\"implicit\" (explicitly, the mirrored walls' yield stiffness is unstable at the acoustic step; "
                        "docs/model.md §8.1b)");
    cfg.numerics.dt_min = num.number_or("dt_min", 1e-8, 0.0, kInf, "s", true);
    cfg.numerics.dt_max = num.number_or("dt_max", 1e-2, 0.0, kInf, "s", true);
    cfg.numerics.max_mach = num.number_or("max_mach", 1.0, 0.0, kInf, "");  // 0: no limit
    num.reject_unknown();
    if (cfg.numerics.dt_min >= cfg.numerics.dt_max)
        throw CaseError(file + ": key 'numerics.dt_min': expected dt_min < dt_max, got dt_min = " + Section::fmt(cfg.numerics.dt_min) +
                        " s and dt_max = " + Section::fmt(cfg.numerics.dt_max) + " s");
    for (int a = 0; a < 3; ++a)
        if (cfg.dp > cfg.domain.length(a))
            throw CaseError(file + ": key 'numerics.dp': expected dp smaller than the domain extent (" +
                            Section::fmt(cfg.domain.length(a)) + " m along " + std::string(1, "xyz"[a]) + ")");

    for (int a = 0; a < 3; ++a)
        if (cfg.domain.periodic[a] && cfg.domain.length(a) < 3.0 * 2.0 * cfg.h())
            throw CaseError(file + ": key 'domain.periodic': the periodic axis " + std::string(1, "xyz"[a]) + " is " +
                            Section::fmt(cfg.domain.length(a)) +
                            " m long; expected at least 3 kernel supports (6 coef_h dp = " +
                            Section::fmt(6.0 * cfg.h()) + " m)");

    Section mat = section(root, "material", file, true);
    cfg.rho0 = mat.number("rho0", 100.0, 30000.0, "kg/m3");  // below 100: a unit mistake (g/cm3?)
    RheologyParams& r = cfg.rheology;
    r.law = rheology_from_name(mat.string_or("rheology", "", rheology_laws().names()));
    std::string takes;  // this law's parameters, for the messages
    for (const RheologyParameter& par : rheology_parameters())
        if (r.law->parameters.*par.use != ParamUse::Unused) takes += (takes.empty() ? "" : ", ") + std::string(par.key);
    for (const RheologyParameter& par : rheology_parameters()) {
        const ParamUse use = r.law->parameters.*par.use;
        if (use == ParamUse::Unused) {
            if (mat.has(par.key))
                mat.invalid(par.key, std::string("not a parameter of the ") + r.law->name + " law (it takes " + takes + ")");
            continue;
        }
        const double v = use == ParamUse::Required
                             ? mat.number(par.key, par.lo, par.hi, par.unit, nullptr, par.lo_open)
                             : mat.number_or(par.key, par.default_value, par.lo, par.hi, par.unit, par.lo_open);
        r.*par.field = v * par.to_si;
    }
    // laws that diverge at rest (Bingham, HB; HBP laws with n < 1) need a cap
    if (mat.has("mu_max") || r.law->diverges_at_rest(r)) {
        if (!mat.has("mu_max"))
            mat.fail("mu_max", "a number > 0 [Pa s]: the " + rheology_name(r.law) +
                                   " law diverges at rest and needs a cap on mu_eff (required)");
        cfg.numerics.mu_max = mat.number("mu_max", 0.0, kInf, "Pa s", nullptr, true);
    }
    mat.reject_unknown();

    const double memory_limit = memory_limit_or_available(max_memory_bytes);
    if (on_terrain) load_terrain_scene(root, file, c, memory_limit);

    // Fluid blocks.
    for (const toml::table* t : array_of_tables(root, "fluid", file)) {
        Section s(t, "fluid", file);
        FluidBlock f;
        f.box = read_box(s, file);
        const std::array<double, 3> zero{0, 0, 0};
        f.velocity = s.vec3("velocity", &zero, "m/s");
        f.hydrostatic = s.boolean_or("hydrostatic", false);
        s.reject_unknown();
        if (!inside_domain(f.box, cfg.domain)) throw CaseError(file + ": a [[fluid]] box lies outside [domain]");
        c.fluids.push_back(f);
    }
    if (c.fluids.empty() && !on_terrain) throw CaseError(file + ": key 'fluid': expected at least one [[fluid]] box");

    // Walls.
    // (a support of a whole number of spacings, coef_h = 1.5, stays that number: 2h / dp is 3 in
    // exact arithmetic, 3.0000000000000004 at some dp)
    const int min_layers = static_cast<int>(std::ceil(2.0 * cfg.h() / cfg.dp - 1e-9));
    for (const toml::table* t : array_of_tables(root, "wall", file)) {
        Section s(t, "wall", file);
        WallBlock w;
        w.name = s.name_or("name", "");
        const std::string type = s.string_or("type", "box", {"box", "tank"});
        w.type = type == "tank" ? WallBlock::Type::Tank : WallBlock::Type::Box;
        w.box = read_box(s, file);
        if (w.type == WallBlock::Type::Tank) {
            w.layers = s.integer_or("layers", min_layers, 1, 100);
            const std::vector<std::string> all{"-x", "+x", "-y", "+y", "-z", "+z"};
            const auto sides = s.strings("sides", all, {"-x", "+x", "-y", "+y", "-z"});
            w.sides.fill(false);
            for (const auto& sd : sides) w.sides[std::find(all.begin(), all.end(), sd) - all.begin()] = true;
        }
        if (s.has("face_normal")) {  // a monitored face: force normal to it, wetted area, pressure
            if (w.type != WallBlock::Type::Box) s.fail("face_normal", "a [[wall]] of type \"box\"");
            FaceSpec f;
            f.body = w.name;
            f.normal = s.vec3("face_normal", nullptr, "unit vector, the direction the fluid pushes the wall");
            const double n = std::sqrt(f.normal[0] * f.normal[0] + f.normal[1] * f.normal[1] + f.normal[2] * f.normal[2]);
            if (!(n > 0)) s.fail("face_normal", "a non-zero vector");
            for (double& v : f.normal) v /= n;
            // default area: the box face across an axis-aligned normal
            double area = 0.0;
            for (int a = 0; a < 3; ++a)
                if (std::abs(std::abs(f.normal[a]) - 1.0) < 1e-9)
                    area = (w.box.hi[(a + 1) % 3] - w.box.lo[(a + 1) % 3]) * (w.box.hi[(a + 2) % 3] - w.box.lo[(a + 2) % 3]);
            f.area_m2 = s.number_or("face_area", area, 0.0, kInf, "m2", true);
            if (!(f.area_m2 > 0)) s.fail("face_area", "the loaded face area (required when face_normal is not along an axis)");
            if (s.has("approach_section")) f.approach_section = s.string_or("approach_section", "", {});  // checked against the sections later
            c.monitors.faces.push_back(f);
        } else if (s.has("face_area") || s.has("approach_section")) {
            s.fail(s.has("face_area") ? "face_area" : "approach_section", "only together with face_normal");
        }
        s.reject_unknown();
        c.walls.push_back(w);
    }
    if (c.body_names().size() > 60000) throw CaseError(file + ": too many wall bodies");
    if (!on_terrain) {  // before any particle is built
        check_memory(file, cfg.dp, [&](double dp) { return box_case_counts(c, dp); }, memory_limit);
        check_box_lattice(c);
    }

    // [basal_friction]: a Voellmy-type bed or the bulk law at the bed, on chosen bodies (default: the terrain)
    Section bf = section(root, "basal_friction", file, false);
    const std::string bed_law = bf.string_or("law", "none", {"none", "voellmy", "rheology"});
    if (bed_law != "none") {
        if (bed_law == "voellmy") {
            cfg.basal.voellmy.mu = bf.number("mu", 0.0, 10.0, "", nullptr);
            cfg.basal.voellmy.xi = bf.number("xi", 0.0, 1e6, "m/s2", nullptr, true);
        } else {
            cfg.basal.law = BasalFriction::Law::Rheology;
            for (const char* k : {"mu", "xi"})
                if (bf.has(k)) bf.fail(k, "only with law = \"voellmy\" (law = \"rheology\" takes the [material]'s law)");
        }
        const auto names = c.body_names();
        const auto on = bf.strings("bodies", names, on_terrain ? std::vector<std::string>{"terrain"} : std::vector<std::string>{});
        if (on.empty()) bf.fail("bodies", "the walls the debris slides on (names of [[wall]] tables)");
        for (const auto& n : on)
            cfg.basal.bodies.push_back(static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin()));
    } else {
        for (const char* k : {"mu", "xi", "bodies"})
            if (bf.has(k)) bf.fail(k, "only with law = \"voellmy\" or \"rheology\"");
    }
    bf.reject_unknown();

    Section snd = section(root, "sound", file, false);
    for (const char* k : {"beta", "h_max", "u_max"})
        if (snd.has("speed") && snd.has(k)) snd.fail(k, std::string("either speed or ") + k + ", not both");
    if (snd.has("h_max") && snd.has("u_max")) snd.fail("u_max", "either h_max or u_max, not both");
    if (snd.has("speed")) {
        cfg.sound_speed = snd.number("speed", 0.0, 1e5, "m/s", nullptr, true);
    } else if (snd.has("u_max")) {
        // from the largest flow speed expected: Cs = beta u_max keeps the Mach number <= 1/beta
        const double beta = snd.number_or("beta", 10.0, 0.0, 1000.0, "", true);
        c.sound_u_max_ms = snd.number("u_max", 0.0, 1e4, "m/s", nullptr, true);
        cfg.sound_speed = beta * c.sound_u_max_ms;
    } else {
        const double beta = snd.number_or("beta", 10.0, 0.0, 1000.0, "", true);
        const double hmax = snd.number_or("h_max", expected_flow_depth(c), 0.0, 1e5, "m", true);
        if (g <= 0.0) throw CaseError(file + ": key 'sound.speed': expected a sound speed when gravity is zero");
        cfg.sound_speed = beta * std::sqrt(g * hmax);
    }
    snd.reject_unknown();

    Section out = section(root, "output", file, true);
    c.output.end_time = out.number("end_time", 0.0, 1e7, "s", nullptr, true);
    c.output.interval = out.number_or("interval", c.output.end_time / 10.0, 0.0, 1e7, "s", true);
    c.output.series_every_steps = out.integer_or("series_every_steps", 1, 1, 1000000);
    c.output.snapshots = out.boolean_or("snapshots", true);
    RestRule& rest = c.output.rest;
    rest.stop = out.boolean_or("stop_at_rest", false);
    rest.ke_fraction = out.number_or("rest_ke_fraction", 0.01, 0.0, 1.0, "");
    rest.speed = out.number_or("rest_speed", 0.0, 0.0, 1e3, "m/s");
    rest.duration_s = out.number_or("rest_duration", 2.0, 0.0, 1e6, "s");
    if (rest.ke_fraction == 0.0 && rest.speed == 0.0)
        out.fail("rest_ke_fraction", "a rest criterion: rest_ke_fraction > 0 or rest_speed > 0");
    out.reject_unknown();
    read_monitor_spec(root, file, c);
    return c;
}
}  // namespace

CaseDefinition load_case(const std::string& path, const std::vector<std::string>& overrides,
                         const std::vector<std::string>* without, double max_memory_bytes) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw CaseError(path + ": is a folder; expected a case file (TOML), e.g. " +
                        (std::filesystem::path(path) / "case.toml").string());
    std::ifstream in(path);
    if (!in) throw CaseError(path + ": cannot open the case file (missing or unreadable)");
    std::stringstream ss;
    ss << in.rdbuf();
    if (!in.good() && !in.eof()) throw CaseError(path + ": cannot read the case file");
    return parse_case(ss.str(), path, overrides, without, max_memory_bytes);
}

ParticleSet build_surge_particles(const CaseDefinition& c, std::size_t k) {
    const TerrainScene& t = *c.terrain;
    // ids after the boundary, the first release and the surges before
    std::size_t first = t.boundary_particles + t.plan.particles;
    for (std::size_t j = 0; j < k; ++j) first += t.surges[j].plan.particles;
    ParticleSet ps;
    add_release_particles(ps, t.columns, t.surges.at(k).plan, c.solver.rho0, -c.solver.gravity[2], c.solver.sound_speed);
    for (std::size_t i = 0; i < ps.size(); ++i) ps.id[i] = static_cast<std::uint32_t>(first + i);
    return ps;
}

std::pair<std::uint32_t, std::uint32_t> inflow_ids(const CaseDefinition& c, std::size_t i) {
    const TerrainScene& ts = *c.terrain;
    std::size_t first = ts.boundary_particles + ts.plan.particles;
    for (const Surge& sg : ts.surges) first += sg.plan.particles;
    for (std::size_t j = 0; j < i; ++j) first += ts.inflows[j].max_particles;
    const std::size_t end = first + ts.inflows.at(i).max_particles;
    if (end >= UINT32_MAX) throw CaseError(c.source + ": key 'inflow': more particles than the engine indexes (32-bit ids)");
    return {static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(end)};
}

std::array<double, 3> inflow_place(const CaseDefinition& c, std::size_t i, std::size_t place) {
    const ColumnGrid& cols = c.terrain->columns;
    const auto [k, l] = c.terrain->inflows.at(i).slots.at(place);
    const int a = static_cast<int>(k % static_cast<std::size_t>(cols.ni)), b = static_cast<int>(k / static_cast<std::size_t>(cols.ni));
    return {cols.map_x(a) - cols.frame.ox, cols.map_y(b) - cols.frame.oy, cols.ground[k] - cols.frame.oz + l * cols.dp};
}

ParticleSet build_inflow_slab(const CaseDefinition& c, std::size_t i, std::size_t first, const std::vector<std::size_t>& places) {
    const TerrainScene& ts = *c.terrain;
    const Inflow& in = ts.inflows.at(i);
    const ColumnGrid& cols = ts.columns;
    const double dp = cols.dp, rho0 = c.solver.rho0, g = -c.solver.gravity[2];
    const tait::Params eos{rho0, c.solver.sound_speed};
    // hydrostatic below the slab's top in each column (ground + (top layer + 1/2) dp)
    std::map<std::size_t, std::uint32_t> top;
    for (std::size_t p : places) {
        const auto [k, l] = in.slots.at(p);
        top[k] = std::max(top[k], l);
    }
    ParticleSet ps;
    const double m = rho0 * dp * dp * dp;
    for (std::size_t p : places) {
        const auto [k, l] = in.slots[p];
        const auto x = inflow_place(c, i, p);
        ps.add(x[0], x[1], x[2], m, tait::density(rho0 * g * (top[k] - l + 0.5) * dp, eos), Kind::Fluid, 0);
    }
    // downstream at the stream's velocity, following the ground along the flow
    const double u = in.velocity_ms, nx = in.downstream[0], ny = in.downstream[1];
    const std::size_t id0 = inflow_ids(c, i).first + first;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const double x = ps.x[p] + cols.frame.ox, y = ps.y[p] + cols.frame.oy;
        const Raster::Sample up = ts.edited.sample(x - dp * nx, y - dp * ny), down = ts.edited.sample(x + dp * nx, y + dp * ny);
        const double slope = up.ok && down.ok ? (down.value - up.value) / (2 * dp) : 0.0;
        ps.vx[p] = static_cast<Real>(u * nx);
        ps.vy[p] = static_cast<Real>(u * ny);
        ps.vz[p] = static_cast<Real>(u * slope);
        ps.id[p] = static_cast<std::uint32_t>(id0 + p);
    }
    return ps;
}

void check_out_dir_holds_no_input(const std::vector<std::string>& inputs, const std::string& out_dir, const std::string& option) {
    if (out_dir.empty()) return;  // refused where the folder is made
    std::error_code ec;
    const fs::path out = fs::weakly_canonical(fs::absolute(out_dir), ec);
    if (ec) return;  // a folder that cannot be resolved is refused where it is made
    for (const std::string& f : inputs) {
        const fs::path in = fs::weakly_canonical(f, ec);
        if (ec) continue;
        const auto rel = in.lexically_relative(out);
        if (!rel.empty() && *rel.begin() != "..")
            throw CaseError(option + " " + out_dir + ": the folder holds the input " + f +
                            ", which the run's results could overwrite; write the results to a folder of their own "
                            "(e.g. " + option + " " + (fs::path(out_dir) / "results").string() + ")");
    }
}

double expected_flow_depth(const CaseDefinition& c) {
    const auto& gv = c.solver.gravity;
    const double g = gravity_norm(c.solver);
    if (c.terrain) {
        double h = c.terrain->plan.max_height_m;
        for (const Surge& sg : c.terrain->surges) h = std::max(h, sg.plan.max_height_m);
        for (const Inflow& in : c.terrain->inflows) h = std::max(h, in.depth_m);  // the stream's depth at the peak
        return h;
    }
    double h = 0.0;  // tallest fluid block along -g
    for (const auto& f : c.fluids) {
        double top = -1e300, bot = 1e300;
        for (int k = 0; k < 8; ++k) {
            double hh = 0.0;
            for (int a = 0; a < 3; ++a) hh -= gv[a] / (g > 0 ? g : 1) * ((k >> a) & 1 ? f.box.hi[a] : f.box.lo[a]);
            top = std::max(top, hh);
            bot = std::min(bot, hh);
        }
        h = std::max(h, top - bot);
    }
    return h;
}

std::optional<YieldStiffness> yield_stiffness(const CaseDefinition& c) {
    const SolverConfig& cfg = c.solver;
    if (cfg.numerics.viscous_limit != ViscousLimit::RateDependent) return std::nullopt;
    if (cfg.numerics.viscous_integration == ViscousIntegration::Implicit) return std::nullopt;  // solved, any stiffness
    YieldStiffness y;
    y.depth_m = expected_flow_depth(c);
    const double p_bed = cfg.rho0 * gravity_norm(cfg) * y.depth_m;
    // mu_eff and its rate-dependent part as the strain rate goes to zero: the yield part's
    // (1 - exp(-m gd)) / gd -> m is within 0.05% of m at gd = 1e-6 1/s for m <= 1000 s
    constexpr double kAtRest = 1e-6;
    const ViscosityEvaluator::Result v = ViscosityEvaluator(cfg.rheology, cfg.numerics.mu_max)(kAtRest, p_bed);
    y.mu_at_rest_pa_s = v.mu_eff;
    if (!std::isfinite(v.mu_eff) || !(v.mu_eff > 2.0 * v.rate_dependent)) return std::nullopt;  // no yield part to speak of
    const double h = cfg.h();
    y.dt_yield_s = cfg.numerics.viscous_number * h * h * cfg.rho0 / v.mu_eff;
    y.dt_step_s = std::min(cfg.numerics.dt_max, cfg.numerics.cfl * h / cfg.sound_speed);
    y.ratio = y.dt_step_s / y.dt_yield_s;
    if (!(y.ratio > 1.0)) return std::nullopt;
    return y;
}

std::string yield_stiffness_warning(const YieldStiffness& y) {
    std::ostringstream w;
    w.precision(3);
    w << "the yield stress at rest is " << y.ratio << "x stiffer than the time step integrates stably (mu_eff -> "
      << y.mu_at_rest_pa_s << " Pa s as the strain rate goes to zero at the bed of a " << y.depth_m
      << " m deep flow: explicit viscous limit " << y.dt_yield_s << " s against the step " << y.dt_step_s
      << " s, which numerics.viscous_limit = \"rate_dependent\" leaves it out of): a deposit resting on a slope below its "
         "yield threshold creeps faster than the law allows (2.5-13x the law's creep at 38-77x on a 10 deg slope, "
         "docs/verification.md), so at_rest and the extent of such a deposit are approximate; viscous_limit = "
         "\"apparent\" integrates it stably at up to "
      << y.ratio << "x the steps, viscous_integration = \"implicit\" solves it at each step, a smaller material.m makes it less stiff";
    return w.str();
}

std::vector<std::string> unit_warnings(const CaseDefinition& c) {
    // per [material] key of rheology_parameters(): the bound under which a value above 0 looks
    // like the unit named here, and that unit's size in the key's own unit
    struct Suspect {
        const char* key;
        double below;
        const char* unit;
        double in_key_unit;
        const char* usual;
    };
    static const Suspect suspects[] = {
        {"phi_deg", kPhiLooksLikeRadiansDeg, "rad", 180.0 / M_PI, "debris: about 15-40 deg"},
        {"c", kCohesionLooksLikeKpaPa, "kPa", 1e3, "0 for cohesionless debris"},
    };
    std::vector<std::string> out;
    const RheologyParams& r = c.solver.rheology;
    for (const RheologyParameter& par : rheology_parameters())
        for (const Suspect& s : suspects) {
            const double v = r.*par.field / par.to_si;  // as the case file gives it
            if (par.key != std::string(s.key) || r.law->parameters.*par.use == ParamUse::Unused || !(v > 0.0 && v < s.below))
                continue;
            std::ostringstream w;
            w << c.source << ": key 'material." << par.key << "' = " << std::setprecision(3) << v << " " << par.unit
              << ": under " << s.below << " " << par.unit << " it looks like " << s.unit << " (" << v << " " << s.unit
              << " = " << std::setprecision(6) << v * s.in_key_unit << " " << par.unit << "); the key takes " << par.unit
              << " (" << s.usual << ")";
            out.push_back(w.str());
        }
    if (c.terrain) {
        // the depth as given, or a volume's or a raster's mean depth over the release's columns
        auto depth_key = [](const std::string& table, const ReleaseSpec& r) {
            return table + (r.depth_raster ? ".depth_raster' (its mean depth)" : r.depth > 0 ? ".depth'" : ".volume' (its mean depth)");
        };
        auto release = [&](const std::string& table, const ReleaseSpec& spec, const ReleasePlan& plan) {
            if (plan.particles == 0 || !(plan.depth_m > kReleaseDepthLooksLikeCmM)) return;
            std::ostringstream w;
            w << c.source << ": key '" << depth_key(table, spec) << " = " << std::setprecision(4) << plan.depth_m
              << " m: over " << kReleaseDepthLooksLikeCmM << " m it looks like cm (" << plan.depth_m
              << " cm = " << plan.depth_m * 1e-2 << " m); depths are in m (debris-flow releases: about 0.5-10 m deep)";
            out.push_back(w.str());
        };
        release("release", c.terrain->release, c.terrain->plan);
        for (std::size_t k = 0; k < c.terrain->surges.size(); ++k)
            release("surge[" + std::to_string(k) + "]", c.terrain->surges[k].spec, c.terrain->surges[k].plan);
    }
    if (c.terrain && c.monitors.maps.inundation_depth_m > kInundationDepthLooksLikeCmM) {
        std::ostringstream w;
        const double v = c.monitors.maps.inundation_depth_m;
        w << c.source << ": key 'maps.inundation_depth' = " << std::setprecision(4) << v << " m: over " << kInundationDepthLooksLikeCmM
          << " m it looks like cm (" << v << " cm = " << v * 1e-2 << " m); the key takes m (hazard maps: about 0.1-0.5 m)";
        out.push_back(w.str());
    }
    if (c.sound_u_max_ms > kSpeedLooksLikeCmPerS) {
        std::ostringstream w;
        w << c.source << ": key 'sound.u_max' = " << std::setprecision(4) << c.sound_u_max_ms << " m/s: over "
          << kSpeedLooksLikeCmPerS << " m/s it looks like cm/s (" << c.sound_u_max_ms << " cm/s = " << c.sound_u_max_ms * 1e-2
          << " m/s); the key takes m/s (debris flows: about 1-30 m/s), and the sound speed from it, Cs = "
          << std::setprecision(6) << c.solver.sound_speed << " m/s, sets the time step (dt ~ h / Cs)";
        out.push_back(w.str());
    }
    return out;
}

std::vector<std::string> plan_warnings(const CaseDefinition& c) {
    std::vector<std::string> out;
    const double end = c.output.end_time;
    auto warn = [&](const std::string& key, const std::string& what) { out.push_back(c.source + ": key '" + key + "': " + what); };
    auto fmt = [](double v) {
        std::ostringstream o;
        o << std::setprecision(4) << v;
        return o.str();
    };
    if (c.terrain) {
        for (const Surge& sg : c.terrain->surges)
            if (sg.start_s >= end)
                warn("surge (" + sg.name + ").start", "the surge starts at " + fmt(sg.start_s) + " s, at or after output.end_time = " +
                                                          fmt(end) + " s: it never enters the run");
        for (const Inflow& in : c.terrain->inflows) {
            const double total = in.volume(), late = total - in.volume_until(end);
            if (late > 1e-9 * total)
                warn("inflow (" + in.name + ").hydrograph",
                     fmt(late) + " of its " + fmt(total) + " m3 (" + fmt(100.0 * late / total) + "%) comes after output.end_time = " +
                         fmt(end) + " s (the hydrograph runs to " + fmt(in.hydrograph.back()[0]) + " s) and never enters the run");
        }
    }
    auto longer = [&](const std::string& key, double v, const std::string& what) {
        if (v > end)
            warn(key, fmt(v) + " s is longer than the run (output.end_time = " + fmt(end) + " s): " + what);
    };
    // the windows where they apply and differ from their defaults (1 s each, kept for short
    // verification runs, whose filtered peaks then average what there is)
    if (!c.monitors.sections.empty() && c.monitors.discharge_window_s != MonitorSpec{}.discharge_window_s)
        longer("monitors.discharge_window", c.monitors.discharge_window_s, "every section's filtered peak discharge averages the whole run");
    const bool loads = !c.monitors.faces.empty() ||
                       (c.terrain && (!c.terrain->structures.dams.empty() || !c.terrain->structures.basins.empty()));
    if (loads && c.monitors.loads.filter_window_s != LoadSpec{}.filter_window_s)
        longer("loads.filter_window", c.monitors.loads.filter_window_s, "every filtered peak force averages the whole run");
    if (c.output.rest.stop)
        longer("output.rest_duration", c.output.rest.duration_s, "the run cannot end at rest before end_time");
    // an output interval shorter than the acoustic time step writes at every step (a snapshot
    // and a checkpoint each time, or a sample of every monitor)
    const double dt = c.solver.numerics.cfl * c.solver.h() / c.solver.sound_speed;
    auto per_step = [&](const std::string& key, double v, const std::string& what) {
        if (v > 0 && v < dt)
            warn(key, fmt(v) + " s is shorter than the time step (about cfl h / Cs = " + fmt(dt) + " s): " + what +
                          " at every step, which then costs more than the steps");
    };
    per_step("output.interval", c.output.interval, "the run writes a snapshot and its checkpoint");
    per_step("monitors.interval", c.monitors.interval_s, "every monitor samples");
    // a sound speed a shallow-water wave of the flow's depth outruns: the flow is then
    // supersonic, far from weak compressibility (the run's Mach warning comes only as it runs)
    const double g = gravity_norm(c.solver), h = expected_flow_depth(c), shallow = std::sqrt(g * h);
    if (g > 0 && h > 0 && c.solver.sound_speed < kMinSoundOverShallowWave * shallow)
        warn("sound", "Cs = " + fmt(c.solver.sound_speed) + " m/s is under " + fmt(kMinSoundOverShallowWave) + " sqrt(g h) = " +
                          fmt(kMinSoundOverShallowWave * shallow) + " m/s for the flow's " + fmt(h) +
                          " m depth: a flow at sqrt(g h) runs at Mach " + fmt(shallow / c.solver.sound_speed) +
                          ", where weakly compressible SPH needs <= 0.1 (the default Cs = 10 sqrt(g h_max))");
    if (c.terrain) {
        const Raster& dem = c.terrain->dem;
        // a section (or an inflow's inlet) drawn along the fall line at its middle measures (or
        // lets in) no flow across it
        auto across = [&](const Polyline& line, const std::string& key, const std::string& what) {
            const Point2 a = line.front(), b = line.back(), mid = point_at_arc(line, 0.5 * polyline_length(line));
            const Raster::Sample g = dem.sample(mid.x, mid.y);
            const double chord = std::hypot(b.x - a.x, b.y - a.y), slope = std::hypot(g.dzdx, g.dzdy);
            if (!g.ok || !(chord > 0) || slope < kSectionFlatSlope) return;
            const double along = std::abs((b.x - a.x) * g.dzdx + (b.y - a.y) * g.dzdy) / (chord * slope);  // |cos| to the fall line
            const double deg = std::acos(std::min(1.0, along)) * 180.0 / M_PI;
            if (deg < kSectionAcrossMinDeg)
                warn(key, "its line runs " + fmt(deg) + " deg from the fall line at its middle (the ground falls " + fmt(100 * slope) +
                              "% along it): " + what + " goes across the flow, not along it");
        };
        for (const SectionSpec& sec : c.monitors.sections) across(sec.line, "section (" + sec.name + ")", "a discharge section");
        for (const Inflow& in : c.terrain->inflows) across(in.line, "inflow (" + in.name + ")", "an inflow's inlet");
        // the front is measured along the flow path from its first point: downhill
        if (c.monitors.flow_path.size() >= 2) {
            const Raster::Sample s0 = dem.sample(c.monitors.flow_path.front().x, c.monitors.flow_path.front().y);
            const Raster::Sample s1 = dem.sample(c.monitors.flow_path.back().x, c.monitors.flow_path.back().y);
            if (s0.ok && s1.ok && s1.value > s0.value)
                warn("monitors.flow_path", "it runs uphill (ground " + fmt(s0.value) + " m at its first point, " + fmt(s1.value) +
                                               " m at its last): the front and the run-out are measured along it from its first "
                                               "point; give it from the release downstream");
        }
    }
    if (!c.terrain && c.solver.gravity[2] > 0.0)
        warn("physics.gravity", "[" + fmt(c.solver.gravity[0]) + ", " + fmt(c.solver.gravity[1]) + ", " + fmt(c.solver.gravity[2]) +
                                    "] m/s2 points up (z > 0): gravity is -9.81 m/s2 along z for a bed in the x-y plane");
    return out;
}

ParticleSet build_particles(const CaseDefinition& c, std::vector<std::string>* warnings) {
    const SolverConfig& cfg = c.solver;
    if (const auto y = yield_stiffness(c); y && warnings) warnings->push_back(yield_stiffness_warning(*y));
    if (warnings) {
        for (std::string& w : unit_warnings(c)) warnings->push_back(std::move(w));
        for (std::string& w : plan_warnings(c)) warnings->push_back(std::move(w));
    }
    if (c.terrain) {
        ParticleSet ps = scene_boundary_particles(*c.terrain);
        add_release_particles(ps, c.terrain->columns, c.terrain->plan, cfg.rho0, -cfg.gravity[2], cfg.sound_speed);
        return ps;
    }
    ParticleBuilder b(cfg.dp, cfg.rho0);
    const auto names = c.body_names();
    for (const auto& w : c.walls) {
        const auto body = static_cast<std::uint16_t>(std::find(names.begin(), names.end(), w.name) - names.begin());
        if (w.type == WallBlock::Type::Tank) b.add_tank(w.box, w.layers, w.sides, body);
        else b.add_boundary(w.box, body);
    }
    std::vector<char> hydrostatic;
    std::size_t fluid = 0;
    const double v1 = cfg.dp * cfg.dp * cfg.dp;
    for (std::size_t k = 0; k < c.fluids.size(); ++k) {
        const auto& f = c.fluids[k];
        const std::size_t before = b.particles().size(), sites = b.lattice_sites(f.box);
        const std::size_t added = b.add_fluid(f.box, f.velocity);
        fluid += added;
        hydrostatic.resize(before, 0);
        hydrostatic.resize(b.particles().size(), f.hydrostatic ? 1 : 0);
        // what a box loses: to walls or an earlier box (overlap), or all of it (thinner than dp)
        std::ostringstream w;
        w.precision(4);
        if (sites == 0)
            w << "[[fluid]] " << k + 1 << " is thinner than dp = " << cfg.dp << " m on some axis: it makes no particle";
        else if (added < sites)
            w << "[[fluid]] " << k + 1 << ": " << sites - added << " of its " << sites << " particles ("
              << static_cast<double>(sites - added) * v1 << " m3 of " << static_cast<double>(sites) * v1
              << " m3) lie inside a wall or an earlier fluid box and are left out";
        if (!w.str().empty() && warnings) warnings->push_back(w.str());
    }
    if (!c.fluids.empty() && fluid == 0)
        throw CaseError(c.source + ": key 'fluid': the [[fluid]] boxes make no particle (each is thinner than dp = " +
                        Section::fmt(cfg.dp) + " m or lies inside a wall): expected at least one box holding fluid");
    ParticleSet ps = b.take();
    hydrostatic.resize(ps.size(), 0);
    // Dynamic boundary particles under and beside a fluid at rest must already carry its
    // pressure, or the fluid first falls onto them and rings: those within one kernel support.
    if (std::find(hydrostatic.begin(), hydrostatic.end(), 1) != hydrostatic.end())
        set_hydrostatic_start(ps, hydrostatic,
                              HydrostaticStart{cfg.gravity, cfg.domain, cfg.dp, cfg.rho0, cfg.sound_speed, 2.0 * cfg.h()});
    const Domain& d = cfg.domain;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const double p[3] = {ps.x[i], ps.y[i], ps.z[i]};
        for (int a = 0; a < 3; ++a)
            if (p[a] < d.lo[a] || p[a] > d.hi[a])
                throw CaseError(c.source + ": a " + std::string(ps.kind[i] == Kind::Fluid ? "[[fluid]]" : "[[wall]]") +
                                " particle at " + Section::fmt(p[a]) + " m on axis " + std::string(1, "xyz"[a]) +
                                " lies outside [domain]");
    }
    return ps;
}

}  // namespace debrisflow

#include "debrisflow/scenarios/checkpoint.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/core/rheology.hpp"
#include "../fnv1a.hpp"

namespace debrisflow {

namespace {

constexpr char kMagic[8] = {'D', 'F', 'C', 'K', 'P', 'T', '1', '3'};
// the format before the boundary grid's drift (BoundarySelection::wall_grid_drift): read with 0
constexpr char kMagic12[8] = {'D', 'F', 'C', 'K', 'P', 'T', '1', '2'};

// FNV-1a (64 bit) over every byte after the magic: the file's last 8 bytes, so flipped bits and
// partial writes are found before a resume uses them. Its offset basis has lost a digit of the
// standard one (1469598103934665603): it stays, or no checkpoint written so far would resume.
constexpr std::uint64_t kChecksumOffset = 1469598103934665603ull;

// The stream with the checksum of what passes through it.
struct HashedOut {
    std::ofstream& o;
    Fnv1a sum{kChecksumOffset};
    void write(const char* p, std::size_t n) {
        o.write(p, static_cast<std::streamsize>(n));
        sum.add(p, n);
    }
};
struct HashedIn {
    std::ifstream& in;
    Fnv1a sum{kChecksumOffset};
    bool read(char* p, std::size_t n) {
        if (!in.read(p, static_cast<std::streamsize>(n))) return false;
        sum.add(p, n);
        return true;
    }
};

template <class T>
void put(HashedOut& o, const T& v) {
    o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T, class A>
void put_vec(HashedOut& o, const std::vector<T, A>& v) {
    put<std::uint64_t>(o, v.size());
    o.write(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
void put_string(HashedOut& o, const std::string& s) {
    put<std::uint64_t>(o, s.size());
    o.write(s.data(), s.size());
}
template <class T>
T get(HashedIn& in, const std::string& path) {
    T v;
    if (!in.read(reinterpret_cast<char*>(&v), sizeof(T))) throw std::runtime_error(path + ": truncated checkpoint");
    return v;
}
template <class T, class A>
void get_vec(HashedIn& in, std::vector<T, A>& v, const std::string& path) {
    const auto n = get<std::uint64_t>(in, path);
    if (n > (1ull << 34)) throw std::runtime_error(path + ": corrupt checkpoint");
    v.resize(n);
    if (!in.read(reinterpret_cast<char*>(v.data()), n * sizeof(T))) throw std::runtime_error(path + ": truncated checkpoint");
}
std::string get_string(HashedIn& in, const std::string& path, std::uint64_t max) {
    const auto len = get<std::uint64_t>(in, path);
    if (len > max) throw std::runtime_error(path + ": corrupt checkpoint");
    std::string s(len, '\0');
    if (!in.read(s.data(), len)) throw std::runtime_error(path + ": truncated checkpoint");
    return s;
}

// The shortest text that reads back as the same double ("0.1", not "0.10000000000000001").
std::string exact_text(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

// The material parameter a fingerprint line of RheologyParams::phi and the like is written
// from: "material." + the case file's key (phi_deg), in the case file's unit.
const RheologyParameter& parameter_of(double RheologyParams::*field) {
    for (const auto& p : rheology_parameters())
        if (p.field == field) return p;
    throw std::logic_error("checkpoint: a material field without a case-file parameter");
}

}  // namespace

std::vector<std::string> physics_fingerprint(const SolverConfig& s) {
    std::vector<std::string> out;
    auto add = [&](const std::string& key, double v) { out.push_back(key + " = " + exact_text(v)); };
    const NumericalOptions& n = s.numerics;
    const RheologyParams& r = s.rheology;
    add("numerics.dp", s.dp);
    add("numerics.coef_h", n.coef_h);
    add("material.rho0", s.rho0);
    add("sound speed Cs", s.sound_speed);
    add("gravity x", s.gravity[0]);
    add("gravity y", s.gravity[1]);
    add("gravity z", s.gravity[2]);
    out.push_back(std::string("material.rheology = ") + rheology_name(r.law));
    for (const auto& p : rheology_parameters())  // as the case file gives them (phi_deg in degrees)
        add("material." + std::string(p.key), r.*p.field / p.to_si);
    auto named = [&](const std::string& key, const std::string& name) { out.push_back(key + " = " + name); };
    named("numerics.kernel", kernel_name(n.kernel));
    named("numerics.density_diffusion", density_diffusion_name(n.diffusion));
    add("numerics.delta", n.delta);
    add("numerics.artificial_viscosity", n.artificial_viscosity);
    if (n.artificial_stress > 0)  // (absent when off: older checkpoints keep their fingerprint)
        add("numerics.artificial_stress", n.artificial_stress);
    add("numerics.cfl", n.cfl);
    add("numerics.viscous_number", n.viscous_number);
    named("numerics.viscous_limit", viscous_limits().name_of(n.viscous_limit));
    named("numerics.integrator", integrators().name_of(n.integrator));
    named("numerics.viscous_stabilisation", n.viscous_stabilisation ? "true" : "false");
    if (n.boundary != BoundaryModel::Dbc)  // (absent with DBC: older checkpoints keep their fingerprint)
        named("numerics.boundary", boundary_models().name_of(n.boundary));
    if (n.viscous_integration != ViscousIntegration::Explicit) {  // (absent when explicit: older checkpoints keep theirs)
        named("numerics.viscous_integration", viscous_integrations().name_of(n.viscous_integration));
        add("numerics.viscous_tolerance", n.viscous_tolerance);
        add("numerics.viscous_max_iterations", n.viscous_max_iterations);
    }
    if (n.wall_velocity != WallVelocity::AtRest)  // (absent at rest: older checkpoints keep theirs)
        named("numerics.wall_velocity", wall_velocities().name_of(n.wall_velocity));
    add("numerics.dt_max", n.dt_max);
    add("material.mu_max", n.mu_max);
    if (s.basal.enabled()) {  // (absent without it: older checkpoints keep their fingerprint)
        if (s.basal.law == BasalFriction::Law::Rheology) {
            out.push_back("basal_friction.law = rheology");
        } else {
            out.push_back("basal_friction.law = voellmy");
            add("basal_friction.mu", s.basal.voellmy.mu);
            add("basal_friction.xi", s.basal.voellmy.xi);
        }
        for (int b : s.basal.bodies) add("basal_friction body", b);
    }
    return out;
}

std::vector<std::string> scene_fingerprint(const ParticleSet& built, const std::vector<std::string>& names) {
    // a hash of each body's positions (as stored: the build is deterministic, the same case
    // gives the same bytes on every machine)
    struct Part {
        std::uint64_t count = 0;
        Fnv1a hash;
    };
    std::map<int, Part> bodies;
    Part fluid;
    for (std::size_t i = 0; i < built.size(); ++i) {
        Part& p = built.kind[i] == Kind::Fluid ? fluid : bodies[built.body[i]];
        ++p.count;
        for (const Real v : {built.x[i], built.y[i], built.z[i]}) p.hash.add_value(v);
    }
    auto line = [](const std::string& what, const Part& p, const char* kind) {
        return std::string(kSceneLine) + what + " = " + std::to_string(p.count) + " " + kind + " particles, positions " +
               p.hash.hex();
    };
    std::vector<std::string> out;
    for (const auto& [b, p] : bodies) {
        const std::string name = b >= 0 && static_cast<std::size_t>(b) < names.size() ? "'" + names[static_cast<std::size_t>(b)] + "'"
                                                                                      : "body " + std::to_string(b);
        out.push_back(line(name, p, "boundary"));
    }
    out.push_back(line("the release", fluid, "fluid"));
    return out;
}

std::string scene_changes(const std::vector<std::string>& stored, const std::vector<std::string>& now) {
    auto scene = [](const std::vector<std::string>& lines) {
        std::map<std::string, std::string> m;  // what -> the rest of the line
        const std::size_t n = std::string(kSceneLine).size();
        for (const auto& l : lines) {
            if (l.compare(0, n, kSceneLine) != 0) continue;
            const auto eq = l.find(" = ", n);
            if (eq != std::string::npos) m[l.substr(n, eq - n)] = l.substr(eq + 3);
        }
        return m;
    };
    const auto a = scene(stored), b = scene(now);
    if (a.empty()) return "";
    std::string changed;
    auto note = [&](const std::string& what) { changed += (changed.empty() ? "" : "; ") + what; };
    for (const auto& [what, v] : a) {
        const auto it = b.find(what);
        if (it == b.end()) note(what + " is gone (it had " + v + ")");
        else if (it->second != v) note(what + ": " + v + " -> " + it->second);
    }
    for (const auto& [what, v] : b)
        if (!a.count(what)) note(what + " is new (" + v + ")");
    return changed;
}

// Checkpoints written before 2026-12-18 held the named choices as their enum codes ("numerics.kernel
// = 0"), the friction angle in radians ("material.phi") and the numbers with 17 digits: their
// lines are read as the lines of today's fingerprint, so such a checkpoint still resumes.
namespace {

std::string upgraded_fingerprint_line(const std::string& line) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) return line;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 3);
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size()) return line;  // a name
    if (key == "material.phi") {  // radians then
        const RheologyParameter& phi = parameter_of(&RheologyParams::phi);
        return "material." + std::string(phi.key) + " = " + exact_text(number / phi.to_si);
    }
    if (value.find_first_not_of("0123456789") != std::string::npos) return key + " = " + exact_text(number);
    const double code = number;  // (a digit string too long for an int is no code either)
    auto as = [&](const auto& registry) {
        for (const auto& choice : registry.choices())
            if (static_cast<int>(choice.value) == code) return key + " = " + choice.name;
        return line;  // an unknown code stays as it was and differs from any name
    };
    if (key == "numerics.kernel") return as(kernels());
    if (key == "numerics.density_diffusion") return as(density_diffusions());
    if (key == "numerics.viscous_limit") return as(viscous_limits());
    if (key == "numerics.integrator") return as(integrators());
    if (key == "numerics.boundary") return as(boundary_models());
    if (key == "numerics.viscous_stabilisation") return key + (code != 0 ? " = true" : " = false");
    return key + " = " + exact_text(number);
}

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& c) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream file(tmp, std::ios::binary);
        if (!file) throw WriteError(write_failure(path, errno));
        file.write(kMagic, sizeof kMagic);
        HashedOut o{file, {}};
        put(o, c.time);
        put<std::uint64_t>(o, c.steps);
        put(o, c.last_dt);
        put(o, c.next_output);
        put(o, c.outflow_mass);
        // every particle field by name, element size and values (ParticleSet::for_each_field)
        std::uint64_t fields = 0;
        c.particles.for_each_field([&](const FieldInfo&, const auto&) { ++fields; });
        put(o, fields);
        c.particles.for_each_field([&](const FieldInfo& f, const auto& a) {
            put_string(o, std::string(f.name));
            put<std::uint64_t>(o, sizeof(a[0]));
            put_vec(o, a);
        });
        put<std::uint64_t>(o, c.boundary_density.size());
        for (const auto& [pid, rho] : c.boundary_density) {
            put(o, pid);
            put(o, rho);
        }
        put(o, c.boundary_selection.drift);
        put(o, c.boundary_selection.wall_grid_drift);
        put_vec(o, c.boundary_selection.ids);
        put<std::uint64_t>(o, c.snapshots.size());
        for (const auto& [t, f] : c.snapshots) {
            put(o, t);
            put_string(o, f);
        }
        put<std::uint64_t>(o, c.initial_fluid);
        put_vec(o, c.watch);
        put_vec(o, c.inflows);
        put_string(o, c.monitors);
        put<std::uint64_t>(o, c.physics.size());
        for (const auto& line : c.physics) put_string(o, line);
        const std::uint64_t sum = o.sum.h;
        file.write(reinterpret_cast<const char*>(&sum), sizeof sum);
        file.close();  // the last buffered bytes are written (and checked) before the rename
        if (file.fail()) {
            const int err = errno;
            std::filesystem::remove(tmp);
            throw WriteError(write_failure(path, err) + "; the previous checkpoint is kept");
        }
    }
    std::filesystem::rename(tmp, path);
}

Checkpoint read_checkpoint(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    if (std::filesystem::is_directory(path)) throw std::runtime_error(path + ": a folder, not a checkpoint file");
    if (!file) throw std::runtime_error(path + ": cannot open the checkpoint");
    char magic[8];
    if (!file.read(magic, 8) || (std::memcmp(magic, kMagic, 8) != 0 && std::memcmp(magic, kMagic12, 8) != 0))
        throw std::runtime_error(path + ": not a debrisflow checkpoint (or another version)");
    HashedIn in{file, {}};
    Checkpoint c;
    c.time = get<double>(in, path);
    c.steps = get<std::uint64_t>(in, path);
    c.last_dt = get<double>(in, path);
    c.next_output = get<double>(in, path);
    c.outflow_mass = get<double>(in, path);
    // the fields by name: the built-in ones must all be there, others become extra fields
    ParticleSet& p = c.particles;
    const auto fields = get<std::uint64_t>(in, path);
    if (fields > 4096) throw std::runtime_error(path + ": corrupt checkpoint");
    std::vector<std::string> found;
    for (std::uint64_t k = 0; k < fields; ++k) {
        const std::string name = get_string(in, path, 256);
        const auto elem = get<std::uint64_t>(in, path);
        bool known = false;
        p.for_each_field([&](const FieldInfo& f, auto& a) {
            if (known || name != f.name) return;
            if (elem != sizeof(a[0])) throw std::runtime_error(path + ": field '" + name + "' has another type (corrupt checkpoint)");
            get_vec(in, a, path);
            known = true;
        });
        if (!known) {
            if (elem != sizeof(Real)) throw std::runtime_error(path + ": field '" + name + "' has another type (corrupt checkpoint)");
            get_vec(in, p.add_field(name, ""), path);
        }
        found.push_back(name);
    }
    const std::size_t n = p.x.size();
    p.for_each_field([&](const FieldInfo& f, const auto& a) {
        if (std::find(found.begin(), found.end(), f.name) == found.end())
            throw std::runtime_error(path + ": no particle field '" + std::string(f.name) + "' (corrupt checkpoint)");
        if (a.size() != n) throw std::runtime_error(path + ": field '" + std::string(f.name) + "' has the wrong length (corrupt checkpoint)");
    });
    const auto nbd = get<std::uint64_t>(in, path);
    if (nbd > (1ull << 34)) throw std::runtime_error(path + ": corrupt checkpoint");
    c.boundary_density.resize(nbd);
    for (auto& [pid, rho] : c.boundary_density) {
        pid = get<std::uint32_t>(in, path);
        rho = get<Real>(in, path);
    }
    c.boundary_selection.drift = get<double>(in, path);
    if (std::memcmp(magic, kMagic, 8) == 0) c.boundary_selection.wall_grid_drift = get<double>(in, path);
    get_vec(in, c.boundary_selection.ids, path);
    const auto ns = get<std::uint64_t>(in, path);
    for (std::uint64_t k = 0; k < ns; ++k) {
        const double t = get<double>(in, path);
        c.snapshots.emplace_back(t, get_string(in, path, 4096));
    }
    c.initial_fluid = get<std::uint64_t>(in, path);
    get_vec(in, c.watch, path);
    get_vec(in, c.inflows, path);
    c.monitors = get_string(in, path, 1ull << 36);
    const auto np = get<std::uint64_t>(in, path);
    if (np > 4096) throw std::runtime_error(path + ": corrupt checkpoint");
    for (std::uint64_t k = 0; k < np; ++k) c.physics.push_back(upgraded_fingerprint_line(get_string(in, path, 4096)));
    const std::uint64_t computed = in.sum.h;
    std::uint64_t stored = 0;
    if (!file.read(reinterpret_cast<char*>(&stored), sizeof stored)) throw std::runtime_error(path + ": truncated checkpoint (no checksum)");
    if (stored != computed || file.peek() != std::char_traits<char>::eof())
        throw std::runtime_error(path + ": checksum mismatch: the checkpoint is corrupt (changed bytes or a partial write); "
                                 "run without --resume to start again");
    // A run writes only finite states (a step that goes non-finite ends it as unstable before
    // any checkpoint): a NaN here is a damaged file, not an unstable run.
    std::string bad;
    static const std::set<std::string> kept_finite = {"x", "y", "z", "vx", "vy", "vz", "density", "mass"};  // Solver::check_state
    c.particles.for_each_field([&](const FieldInfo& f, const auto& a) {
        if constexpr (std::is_floating_point_v<std::decay_t<decltype(a[0])>>) {
            if (!bad.empty() || !kept_finite.count(f.name)) return;  // the name once per field, not per particle
            const auto it = std::find_if(a.begin(), a.end(), [](auto v) { return !std::isfinite(v); });
            if (it != a.end()) {
                const auto i = static_cast<std::size_t>(it - a.begin());
                bad = std::string(f.name) + " of particle " + std::to_string(i) + " (id " + std::to_string(c.particles.id[i]) + ")";
            }
        }
    });
    for (const auto& [pid, rho] : c.boundary_density)
        if (bad.empty() && !std::isfinite(rho)) bad = "the density of boundary particle " + std::to_string(pid);
    if (bad.empty() && !(std::isfinite(c.time) && c.time >= 0)) bad = "the time";
    if (!bad.empty())
        throw std::runtime_error(path + ": the checkpoint holds a non-finite value (" + bad + "), which no run writes: the file is "
                                 "damaged or not from this program; run without --resume to start again");
    return c;
}

}  // namespace debrisflow

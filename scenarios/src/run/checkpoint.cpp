#include "debrisflow/scenarios/checkpoint.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace debrisflow {

namespace {

constexpr char kMagic[8] = {'D', 'F', 'C', 'K', 'P', 'T', '0', '8'};

template <class T>
void put(std::ofstream& o, const T& v) {
    o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T, class A>
void put_vec(std::ofstream& o, const std::vector<T, A>& v) {
    put<std::uint64_t>(o, v.size());
    o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
T get(std::ifstream& in, const std::string& path) {
    T v;
    if (!in.read(reinterpret_cast<char*>(&v), sizeof(T))) throw std::runtime_error(path + ": truncated checkpoint");
    return v;
}
template <class T, class A>
void get_vec(std::ifstream& in, std::vector<T, A>& v, const std::string& path) {
    const auto n = get<std::uint64_t>(in, path);
    if (n > (1ull << 34)) throw std::runtime_error(path + ": corrupt checkpoint");
    v.resize(n);
    if (!in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
        throw std::runtime_error(path + ": truncated checkpoint");
}

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& c) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream o(tmp, std::ios::binary);
        if (!o) throw std::runtime_error(tmp + ": cannot open for writing");
        o.write(kMagic, sizeof kMagic);
        put(o, c.time);
        put<std::uint64_t>(o, c.steps);
        put(o, c.next_output);
        put(o, c.outflow_mass);
        // every particle field by name, element size and values (ParticleSet::for_each_field)
        std::uint64_t fields = 0;
        c.particles.for_each_field([&](const FieldInfo&, const auto&) { ++fields; });
        put(o, fields);
        c.particles.for_each_field([&](const FieldInfo& f, const auto& a) {
            const std::string name(f.name);
            put<std::uint64_t>(o, name.size());
            o.write(name.data(), static_cast<std::streamsize>(name.size()));
            put<std::uint64_t>(o, sizeof(a[0]));
            put_vec(o, a);
        });
        put<std::uint64_t>(o, c.boundary_density.size());
        for (const auto& [pid, rho] : c.boundary_density) {
            put(o, pid);
            put(o, rho);
        }
        put(o, c.boundary_selection.drift);
        put_vec(o, c.boundary_selection.ids);
        put<std::uint64_t>(o, c.snapshots.size());
        for (const auto& [t, f] : c.snapshots) {
            put(o, t);
            put<std::uint64_t>(o, f.size());
            o.write(f.data(), static_cast<std::streamsize>(f.size()));
        }
        put<std::uint64_t>(o, c.initial_fluid);
        put_vec(o, c.watch);
        put<std::uint64_t>(o, c.monitors.size());
        o.write(c.monitors.data(), static_cast<std::streamsize>(c.monitors.size()));
        o.close();  // the last buffered bytes are written (and checked) before the rename
        if (o.fail()) {
            std::filesystem::remove(tmp);
            throw std::runtime_error(tmp + ": write failed (disk full?); the previous checkpoint is kept");
        }
    }
    std::filesystem::rename(tmp, path);
}

Checkpoint read_checkpoint(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open the checkpoint");
    char magic[8];
    if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0)
        throw std::runtime_error(path + ": not a debrisflow checkpoint (or another version)");
    Checkpoint c;
    c.time = get<double>(in, path);
    c.steps = get<std::uint64_t>(in, path);
    c.next_output = get<double>(in, path);
    c.outflow_mass = get<double>(in, path);
    // the fields by name: the built-in ones must all be there, others become extra fields
    ParticleSet& p = c.particles;
    const auto fields = get<std::uint64_t>(in, path);
    if (fields > 4096) throw std::runtime_error(path + ": corrupt checkpoint");
    std::vector<std::string> found;
    for (std::uint64_t k = 0; k < fields; ++k) {
        const auto len = get<std::uint64_t>(in, path);
        if (len > 256) throw std::runtime_error(path + ": corrupt checkpoint");
        std::string name(len, '\0');
        if (!in.read(name.data(), static_cast<std::streamsize>(len))) throw std::runtime_error(path + ": truncated checkpoint");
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
    get_vec(in, c.boundary_selection.ids, path);
    const auto ns = get<std::uint64_t>(in, path);
    for (std::uint64_t k = 0; k < ns; ++k) {
        const double t = get<double>(in, path);
        const auto len = get<std::uint64_t>(in, path);
        if (len > 4096) throw std::runtime_error(path + ": corrupt checkpoint");
        std::string f(len, '\0');
        if (!in.read(f.data(), static_cast<std::streamsize>(len))) throw std::runtime_error(path + ": truncated checkpoint");
        c.snapshots.emplace_back(t, f);
    }
    c.initial_fluid = get<std::uint64_t>(in, path);
    get_vec(in, c.watch, path);
    const auto nm = get<std::uint64_t>(in, path);
    if (nm > (1ull << 36)) throw std::runtime_error(path + ": corrupt checkpoint");
    c.monitors.resize(nm);
    if (!in.read(c.monitors.data(), static_cast<std::streamsize>(nm))) throw std::runtime_error(path + ": truncated checkpoint");
    return c;
}

}  // namespace debrisflow

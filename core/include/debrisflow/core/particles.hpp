#pragma once
// Particles as structure-of-arrays. Order changes when the solver sorts by cell; `id` keeps
// the identity of each particle (its index at creation).
//
// The fields are listed once, in ParticleSet::for_each_field(): reserve, add, permute, the byte
// count, checkpoints and snapshots all visit that list, so a field added there (or at run time
// with add_field()) is carried everywhere.
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "debrisflow/core/parallel.hpp"
#include "debrisflow/core/real.hpp"
#include "debrisflow/core/real_array.hpp"

namespace debrisflow {

enum class Kind : std::uint8_t { Fluid = 0, Boundary = 1 };

/// How a field is named in files. Fields with a `vector` name are components of that vector
/// ("position" becomes the points of a snapshot).
struct FieldInfo {
    const char* name;
    const char* unit;
    const char* vector = nullptr;
    int component = 0;
};

/// A Real field added at run time (a model's per-particle state, a tracer).
struct ExtraField {
    std::string name, unit;
    RealArray values;
};

/// Reused storage for ParticleSet::permute() (kept by a caller that permutes every step, so no
/// array is allocated, zero-filled and freed each time): one array per element type.
struct PermuteScratch {
    RealArray real;
    std::vector<Kind> kind;
    std::vector<std::uint16_t> u16;
    std::vector<std::uint32_t> u32;
    RealArray& of(RealArray&) { return real; }
    std::vector<Kind>& of(std::vector<Kind>&) { return kind; }
    std::vector<std::uint16_t>& of(std::vector<std::uint16_t>&) { return u16; }
    std::vector<std::uint32_t>& of(std::vector<std::uint32_t>&) { return u32; }
    std::size_t bytes() const {
        return real.size() * sizeof(Real) + kind.size() * sizeof(Kind) + u16.size() * sizeof(std::uint16_t) +
               u32.size() * sizeof(std::uint32_t);
    }
};

struct ParticleSet {
    RealArray x, y, z;     // position [m]
    RealArray vx, vy, vz;  // velocity [m/s]
    RealArray rho;         // density [kg/m3]
    RealArray p;           // pressure [Pa] (from the equation of state)
    RealArray mass;        // [kg]
    std::vector<Kind> kind;
    std::vector<std::uint16_t> body;  // boundary body index (0 for fluid)
    std::vector<std::uint32_t> id;
    std::vector<ExtraField> extra;    // fields added with add_field()

    /// Calls f(const FieldInfo&, array&) for every field: the built-in ones in this order, then
    /// the extra ones. The one list of the fields.
    template <class F> void for_each_field(F&& f) { visit(*this, f); }
    template <class F> void for_each_field(F&& f) const { visit(*this, f); }

    std::size_t size() const { return x.size(); }
    std::size_t count(Kind k) const;
    void reserve(std::size_t n);
    /// Appends one particle at rest (extra fields 0); id = current size.
    void add(double px, double py, double pz, double mass_, double rho_, Kind k, std::uint16_t body_);
    /// A new Real field, 0 for every particle; returns its values. Throws if the name is taken.
    RealArray& add_field(const std::string& name, const std::string& unit);
    /// The values of an extra field, or nullptr.
    RealArray* field(const std::string& name);
    const RealArray* field(const std::string& name) const;
    /// Reorders every array: new[i] = old[order[i]] (a shorter order drops the particles it omits).
    void permute(const std::vector<std::uint32_t>& order);
    void permute(const std::vector<std::uint32_t>& order, PermuteScratch& scratch);
    /// Appends every particle of `other`, which must hold the same fields (extra ones by name,
    /// in the same order); throws std::invalid_argument if it does not.
    void append(const ParticleSet& other);
    double total_mass() const;
    /// Bytes held by the fields.
    std::size_t bytes() const;

private:
    template <class Self, class F> static void visit(Self& s, F& f) {
        f(FieldInfo{"x", "m", "position", 0}, s.x);
        f(FieldInfo{"y", "m", "position", 1}, s.y);
        f(FieldInfo{"z", "m", "position", 2}, s.z);
        f(FieldInfo{"vx", "m/s", "velocity", 0}, s.vx);
        f(FieldInfo{"vy", "m/s", "velocity", 1}, s.vy);
        f(FieldInfo{"vz", "m/s", "velocity", 2}, s.vz);
        f(FieldInfo{"density", "kg/m3"}, s.rho);
        f(FieldInfo{"pressure", "Pa"}, s.p);
        f(FieldInfo{"mass", "kg"}, s.mass);
        f(FieldInfo{"kind", "0 fluid, 1 boundary"}, s.kind);
        f(FieldInfo{"body", ""}, s.body);
        f(FieldInfo{"id", ""}, s.id);
        for (auto& e : s.extra) f(FieldInfo{e.name.c_str(), e.unit.c_str()}, e.values);
    }
};

/// Reorders one array: v_new[i] = v[order[i]], in parallel; `scratch` is reused storage.
template <class Array>
void permute_array(Array& v, const std::vector<std::uint32_t>& order, Array& scratch) {
    scratch.resize(order.size());
    parallel_for(order.size(), [&](std::size_t i) { scratch[i] = v[order[i]]; });
    v.swap(scratch);
}

}  // namespace debrisflow

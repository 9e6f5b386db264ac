#pragma once
// Particles as structure-of-arrays. Order changes when the solver sorts by cell; `id` keeps
// the identity of each particle (its index at creation).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "debrisflow/core/parallel.hpp"
#include "debrisflow/core/real.hpp"
#include "debrisflow/core/real_array.hpp"

namespace debrisflow {

enum class Kind : std::uint8_t { Fluid = 0, Boundary = 1 };

/// Reused storage for ParticleSet::permute() (kept by a caller that permutes every step, so no
/// array is allocated, zero-filled and freed each time).
struct PermuteScratch {
    RealArray real;
    std::vector<Kind> kind;
    std::vector<std::uint16_t> body;
    std::vector<std::uint32_t> id;
    std::size_t bytes() const {
        return real.size() * sizeof(Real) + kind.size() * sizeof(Kind) + body.size() * sizeof(std::uint16_t) +
               id.size() * sizeof(std::uint32_t);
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

    std::size_t size() const { return x.size(); }
    std::size_t count(Kind k) const;
    void reserve(std::size_t n);
    /// Appends one particle at rest; id = current size.
    void add(double px, double py, double pz, double mass_, double rho_, Kind k, std::uint16_t body_);
    /// Reorders every array: new[i] = old[order[i]] (a shorter order drops the particles it omits).
    void permute(const std::vector<std::uint32_t>& order);
    void permute(const std::vector<std::uint32_t>& order, PermuteScratch& scratch);
    double total_mass() const;
};

/// Reorders one array: v_new[i] = v[order[i]], in parallel; `scratch` is reused storage.
template <class Array>
void permute_array(Array& v, const std::vector<std::uint32_t>& order, Array& scratch) {
    scratch.resize(order.size());
    parallel_for(order.size(), [&](std::size_t i) { scratch[i] = v[order[i]]; });
    v.swap(scratch);
}

}  // namespace debrisflow

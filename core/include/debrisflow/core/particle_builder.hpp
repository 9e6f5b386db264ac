#pragma once
// Fills boxes with particles on one global lattice (centres at (k + 1/2) dp on every axis), so
// fluid and walls built from different boxes never overlap and never leave gaps.
#include <array>
#include <cstdint>
#include <unordered_set>

#include "debrisflow/core/particles.hpp"

namespace debrisflow {

struct Box {
    std::array<double, 3> lo{0, 0, 0};
    std::array<double, 3> hi{0, 0, 0};
};

class ParticleBuilder {
public:
    ParticleBuilder(double dp, double rho0) : dp_(dp), rho0_(rho0) {}

    /// Boundary particles on the lattice points inside box (points already taken are skipped).
    std::size_t add_boundary(const Box& box, std::uint16_t body);
    /// Boundary layers around an open-topped tank: the lattice points within `layers` dp
    /// outside `inner` on the faces listed in sides ("-x", "+x", "-y", "+y", "-z", "+z").
    std::size_t add_tank(const Box& inner, int layers, const std::array<bool, 6>& sides, std::uint16_t body);
    /// Fluid particles at density rho0, at rest or with a velocity (a hydrostatic start over all
    /// fluid together: set_hydrostatic_start, hydrostatic_start.hpp).
    std::size_t add_fluid(const Box& box, const std::array<double, 3>& velocity);
    /// Lattice sites (k + 1/2) dp inside the box: the particles it holds when nothing else claims them.
    std::size_t lattice_sites(const Box& box) const;

    ParticleSet& particles() { return ps_; }
    ParticleSet take() { return std::move(ps_); }

private:
    template <class F> void for_lattice(const Box& box, const F& f) const;
    bool claim(long long i, long long j, long long k);

    double dp_, rho0_;
    ParticleSet ps_;
    std::unordered_set<std::uint64_t> taken_;
};

}  // namespace debrisflow

#include "debrisflow/core/particle_builder.hpp"

#include <cmath>


namespace debrisflow {

template <class F>
void ParticleBuilder::for_lattice(const Box& box, const F& f) const {
    long long lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        // centre (k + 1/2) dp inside [lo, hi) with a tolerance of 1e-6 dp
        lo[a] = static_cast<long long>(std::ceil(box.lo[a] / dp_ - 0.5 - 1e-6));
        hi[a] = static_cast<long long>(std::floor(box.hi[a] / dp_ - 0.5 - 1e-6));
    }
    for (long long k = lo[2]; k <= hi[2]; ++k)
        for (long long j = lo[1]; j <= hi[1]; ++j)
            for (long long i = lo[0]; i <= hi[0]; ++i) f(i, j, k);
}

std::size_t ParticleBuilder::lattice_sites(const Box& box) const {
    std::size_t n = 1;
    for (int a = 0; a < 3; ++a) {
        const auto lo = static_cast<long long>(std::ceil(box.lo[a] / dp_ - 0.5 - 1e-6));
        const auto hi = static_cast<long long>(std::floor(box.hi[a] / dp_ - 0.5 - 1e-6));
        n *= hi >= lo ? static_cast<std::size_t>(hi - lo + 1) : 0;
    }
    return n;
}

bool ParticleBuilder::claim(long long i, long long j, long long k) {
    const std::uint64_t key = (static_cast<std::uint64_t>(i & 0x1FFFFF) << 42) |
                              (static_cast<std::uint64_t>(j & 0x1FFFFF) << 21) | static_cast<std::uint64_t>(k & 0x1FFFFF);
    return taken_.insert(key).second;
}

std::size_t ParticleBuilder::add_boundary(const Box& box, std::uint16_t body) {
    const double m = rho0_ * dp_ * dp_ * dp_;
    std::size_t added = 0;
    for_lattice(box, [&](long long i, long long j, long long k) {
        if (!claim(i, j, k)) return;
        ps_.add((i + 0.5) * dp_, (j + 0.5) * dp_, (k + 0.5) * dp_, m, rho0_, Kind::Boundary, body);
        ++added;
    });
    return added;
}

std::size_t ParticleBuilder::add_tank(const Box& inner, int layers, const std::array<bool, 6>& sides,
                                      std::uint16_t body) {
    const double t = layers * dp_;
    std::size_t added = 0;
    for (int a = 0; a < 3; ++a)
        for (int s = 0; s < 2; ++s) {
            if (!sides[2 * a + s]) continue;
            Box slab;
            for (int b = 0; b < 3; ++b) {
                // walls cover the corners: extend across the other axes by the wall thickness
                // where that axis has a wall too
                slab.lo[b] = inner.lo[b] - (b != a && sides[2 * b] ? t : 0.0);
                slab.hi[b] = inner.hi[b] + (b != a && sides[2 * b + 1] ? t : 0.0);
            }
            if (s == 0) { slab.hi[a] = inner.lo[a]; slab.lo[a] = inner.lo[a] - t; }
            else { slab.lo[a] = inner.hi[a]; slab.hi[a] = inner.hi[a] + t; }
            added += add_boundary(slab, body);
        }
    return added;
}

std::size_t ParticleBuilder::add_fluid(const Box& box, const std::array<double, 3>& velocity) {
    const double m = rho0_ * dp_ * dp_ * dp_;
    std::size_t added = 0;
    for_lattice(box, [&](long long i, long long j, long long k) {
        if (!claim(i, j, k)) return;
        ps_.add((i + 0.5) * dp_, (j + 0.5) * dp_, (k + 0.5) * dp_, m, rho0_, Kind::Fluid, 0);
        const std::size_t n = ps_.size() - 1;
        ps_.vx[n] = static_cast<Real>(velocity[0]);
        ps_.vy[n] = static_cast<Real>(velocity[1]);
        ps_.vz[n] = static_cast<Real>(velocity[2]);
        ++added;
    });
    return added;
}

}  // namespace debrisflow

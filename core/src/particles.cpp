#include "debrisflow/core/particles.hpp"

namespace debrisflow {

std::size_t ParticleSet::count(Kind k) const {
    std::size_t n = 0;
    for (Kind v : kind) n += (v == k);
    return n;
}

void ParticleSet::reserve(std::size_t n) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &rho, &p, &mass}) v->reserve(n);
    kind.reserve(n);
    body.reserve(n);
    id.reserve(n);
}

void ParticleSet::add(double px, double py, double pz, double mass_, double rho_, Kind k, std::uint16_t body_) {
    id.push_back(static_cast<std::uint32_t>(x.size()));
    x.push_back(static_cast<Real>(px));
    y.push_back(static_cast<Real>(py));
    z.push_back(static_cast<Real>(pz));
    vx.push_back(0);
    vy.push_back(0);
    vz.push_back(0);
    rho.push_back(static_cast<Real>(rho_));
    p.push_back(0);
    mass.push_back(static_cast<Real>(mass_));
    kind.push_back(k);
    body.push_back(body_);
}

void ParticleSet::permute(const std::vector<std::uint32_t>& order) {
    PermuteScratch scratch;
    permute(order, scratch);
}

void ParticleSet::permute(const std::vector<std::uint32_t>& order, PermuteScratch& s) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &rho, &p, &mass}) permute_array(*v, order, s.real);
    permute_array(kind, order, s.kind);
    permute_array(body, order, s.body);
    permute_array(id, order, s.id);
}

double ParticleSet::total_mass() const {
    double m = 0.0;
    for (Real v : mass) m += v;
    return m;
}

}  // namespace debrisflow

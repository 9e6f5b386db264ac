#include "debrisflow/core/particles.hpp"

#include <type_traits>

#include <stdexcept>

namespace debrisflow {

std::size_t ParticleSet::count(Kind k) const {
    std::size_t n = 0;
    for (Kind v : kind) n += (v == k);
    return n;
}

void ParticleSet::reserve(std::size_t n) {
    for_each_field([&](const FieldInfo&, auto& a) { a.reserve(n); });
}

void ParticleSet::add(double px, double py, double pz, double mass_, double rho_, Kind k, std::uint16_t body_) {
    const std::uint32_t next = static_cast<std::uint32_t>(x.size());
    for_each_field([](const FieldInfo&, auto& a) { a.emplace_back(); });
    x.back() = static_cast<Real>(px);
    y.back() = static_cast<Real>(py);
    z.back() = static_cast<Real>(pz);
    rho.back() = static_cast<Real>(rho_);
    mass.back() = static_cast<Real>(mass_);
    kind.back() = k;
    body.back() = body_;
    id.back() = next;
}

void ParticleSet::append(const ParticleSet& other) {
    if (other.extra.size() != extra.size())
        throw std::invalid_argument("particles: appending a set with other fields");
    for (std::size_t k = 0; k < extra.size(); ++k)
        if (other.extra[k].name != extra[k].name) throw std::invalid_argument("particles: appending a set with other fields");
    // the fields of both sets, visited in the same order: the k-th of one is the k-th of the other
    std::size_t k = 0;
    for_each_field([&](const FieldInfo&, auto& mine) {
        std::size_t j = 0;
        other.for_each_field([&](const FieldInfo&, const auto& theirs) {
            if constexpr (std::is_same_v<std::decay_t<decltype(mine)>, std::decay_t<decltype(theirs)>>)
                if (j == k) mine.insert(mine.end(), theirs.begin(), theirs.end());
            ++j;
        });
        ++k;
    });
}

RealArray& ParticleSet::add_field(const std::string& name, const std::string& unit) {
    for_each_field([&](const FieldInfo& f, const auto&) {
        if (name == f.name) throw std::invalid_argument("particles: a field named '" + name + "' exists already");
    });
    extra.push_back({name, unit, RealArray(size(), Real(0))});
    return extra.back().values;
}

RealArray* ParticleSet::field(const std::string& name) {
    for (auto& e : extra)
        if (e.name == name) return &e.values;
    return nullptr;
}

const RealArray* ParticleSet::field(const std::string& name) const {
    return const_cast<ParticleSet*>(this)->field(name);
}

void ParticleSet::permute(const std::vector<std::uint32_t>& order) {
    PermuteScratch scratch;
    permute(order, scratch);
}

void ParticleSet::permute(const std::vector<std::uint32_t>& order, PermuteScratch& s) {
    for_each_field([&](const FieldInfo&, auto& a) { permute_array(a, order, s.of(a)); });
}

double ParticleSet::total_mass() const {
    double m = 0.0;
    for (Real v : mass) m += v;
    return m;
}

std::size_t ParticleSet::bytes() const {
    std::size_t b = 0;
    for_each_field([&](const FieldInfo&, const auto& a) { b += a.size() * sizeof(a[0]); });
    return b;
}

}  // namespace debrisflow

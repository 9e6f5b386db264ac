#include "debrisflow/core/neighbour_search.hpp"

#include "debrisflow/core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace debrisflow {

NeighbourSearch::NeighbourSearch(const Domain& domain, double support, double min_cell)
    : domain_(domain), support_(support) {
    if (!(support > 0.0)) throw std::invalid_argument("neighbour search: support must be positive");
    // periodic axes keep cells of the support, so short periodic boxes still have 3 of them
    static const char* axis_name[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        const double len = domain.length(a);
        if (!(len > 0.0)) throw std::invalid_argument(std::string("domain: empty extent along ") + axis_name[a]);
        const double cell = domain.periodic[a] ? support : std::max(support, min_cell);
        nc_[a] = std::max(1, static_cast<int>(std::floor(len / cell)));
        if (domain.periodic[a] && nc_[a] < 3)
            throw std::invalid_argument(std::string("domain: periodic axis ") + axis_name[a] + " is " +
                                        std::to_string(len) + " m long; it must be at least 3 kernel supports (" +
                                        std::to_string(3 * support) + " m)");
        inv_cell_[a] = nc_[a] / len;
    }
    const double cells = static_cast<double>(nc_[0]) * nc_[1] * nc_[2];
    if (cells > 4.0e9) throw std::invalid_argument("domain: too many cells for the neighbour grid");
}

std::uint32_t NeighbourSearch::cell_index(Real x, Real y, Real z) const {
    return static_cast<std::uint32_t>(
        (static_cast<std::size_t>(cell_coord(z, 2)) * nc_[1] + cell_coord(y, 1)) * nc_[0] + cell_coord(x, 0));
}

int NeighbourSearch::cell_coord(double v, int a) const {
    int k = static_cast<int>(std::floor((v - domain_.lo[a]) * inv_cell_[a]));
    if (k < 0) k = 0;
    if (k >= nc_[a]) k = nc_[a] - 1;
    return k;
}

void NeighbourSearch::compute_keys(const Real* x, const Real* y, const Real* z, std::size_t n) {
    nbin_ = x_bins_for(n, cell_count());
    for (nbin_log2_ = 0; (1 << nbin_log2_) < nbin_; ++nbin_log2_) {}
    x_lo_ = static_cast<Real>(domain_.lo[0]);
    slice_inv_ = static_cast<Real>(inv_cell_[0] * nbin_);
    key_of_.resize(n);
    const std::uint32_t nx = static_cast<std::uint32_t>(nc_[0]);
    parallel_for(n, [&](std::size_t i) {
        const std::uint32_t c = cell_index(x[i], y[i], z[i]);
        key_of_[i] = key_of(c, static_cast<int>(c % nx), x[i]);
    });
}

// Keys: cell, then x slice in the cell. A stable counting sort over them is deterministic;
// inside a slice the points keep their previous order.
std::vector<std::uint32_t> NeighbourSearch::sort_order(const Real* x, const Real* y, const Real* z, std::size_t n) {
    compute_keys(x, y, z, n);
    const std::size_t nkey = cell_count() * static_cast<std::size_t>(nbin_);
    std::vector<std::uint32_t> start(nkey + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++start[key_of_[i] + 1];
    for (std::size_t k = 0; k < nkey; ++k) start[k + 1] += start[k];
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[start[key_of_[i]]++] = static_cast<std::uint32_t>(i);
    return order;
}

void NeighbourSearch::build(const Real* x, const Real* y, const Real* z, std::size_t n) {
    drift_ = 0;
    compute_keys(x, y, z, n);
    const std::size_t nkey = cell_count() * static_cast<std::size_t>(nbin_);
    key_start_.resize(nkey + 1);
    // key_start_[k] = the first point with key >= k: point i starts the keys after its
    // predecessor's up to its own.
    bool sorted = true;
    for (std::size_t i = 1; i < n; ++i) sorted = sorted && key_of_[i - 1] <= key_of_[i];
    if (!sorted) throw std::logic_error("neighbour search: build() needs points sorted by sort_order()");
    parallel_for(n, [&](std::size_t i) {
        const std::size_t k0 = i == 0 ? 0 : std::size_t(key_of_[i - 1]) + 1;
        for (std::size_t k = k0; k <= key_of_[i]; ++k) key_start_[k] = static_cast<std::uint32_t>(i);
    });
    for (std::size_t k = n == 0 ? 0 : std::size_t(key_of_[n - 1]) + 1; k <= nkey; ++k)
        key_start_[k] = static_cast<std::uint32_t>(n);
}

}  // namespace debrisflow

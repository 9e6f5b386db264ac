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

std::vector<std::uint32_t> NeighbourSearch::sort_order(const Real* x, const Real* y, const Real* z, std::size_t n) {
    const std::size_t ncell = static_cast<std::size_t>(nc_[0]) * nc_[1] * nc_[2];
    cell_of_.resize(n);
    parallel_for(n, [&](std::size_t i) { cell_of_[i] = cell_index(x[i], y[i], z[i]); });
    std::vector<std::uint32_t> start(ncell + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++start[cell_of_[i] + 1];
    for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
    std::vector<std::uint32_t> order(n);
    {
        std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) order[next[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    }
    // within each cell by x (ties by index, so the order is deterministic). The points were
    // sorted so at the last step and moved little: each cell arrives nearly sorted, which an
    // insertion sort finishes in about linear time (large cells, as at the first step of a
    // run, take std::sort).
    auto before = [&](std::uint32_t l, std::uint32_t r) { return x[l] < x[r] || (x[l] == x[r] && l < r); };
    parallel_blocks(ncell, 1024, [&](std::size_t c0, std::size_t c1) {
        for (std::size_t c = c0; c < c1; ++c) {
            if (start[c + 1] - start[c] > 128) {
                std::sort(order.begin() + start[c], order.begin() + start[c + 1], before);
                continue;
            }
            for (std::uint32_t k = start[c] + 1; k < start[c + 1]; ++k) {
                const std::uint32_t v = order[k];
                std::uint32_t q = k;
                for (; q > start[c] && before(v, order[q - 1]); --q) order[q] = order[q - 1];
                order[q] = v;
            }
        }
    });
    return order;
}

void NeighbourSearch::build(const Real* x, const Real* y, const Real* z, std::size_t n) {
    const std::size_t ncell = static_cast<std::size_t>(nc_[0]) * nc_[1] * nc_[2];
    cell_of_.resize(n);
    cell_start_.assign(ncell + 1, 0);
    xkey_.assign(x, x + n);
    drift_ = 0;
    parallel_for(n, [&](std::size_t i) { cell_of_[i] = cell_index(x[i], y[i], z[i]); });
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t c = cell_of_[i];
        if (i > 0 && (c < cell_of_[i - 1] || (c == cell_of_[i - 1] && x[i] < x[i - 1])))
            throw std::logic_error("neighbour search: build() needs points sorted by sort_order()");
        ++cell_start_[c + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
}

}  // namespace debrisflow

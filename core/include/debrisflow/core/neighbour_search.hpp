#pragma once
// Cell-linked-list neighbour search over caller-owned coordinate arrays
// (interface in the spirit of CompactNSearch: the caller keeps the data, the search keeps cells).
//
// Cells have the size of the kernel support (at least), so the neighbours of a particle lie in
// the 27 cells around its own. Usage per step:
//   1. order = search.sort_order(x, y, z, n);  the caller permutes all its arrays by `order`
//      (cell-ordered storage: particles of one cell, and of consecutive cells along x, are
//      contiguous, so each of the 9 (y,z) rows of the stencil is one contiguous index range;
//      inside a cell they are ordered by x slice (each cell is cut into x_bins() slices along x),
//      so the part of a row within the support along x is found by two table lookups);
//   2. search.build(x, y, z, n) on the sorted arrays;
//   3. search.for_each_neighbour(i, x, y, z, f) calls f(j, dx, dy, dz, r2) for every j != i with
//      r2 = |x_i - x_j|^2 < support^2, where (dx, dy, dz) = x_i - x_j with the periodic image.
// Periodic axes need at least 3 cells (length >= 3 support) so no image is visited twice.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "debrisflow/core/domain.hpp"
#include "debrisflow/core/force_inline.hpp"
#include "debrisflow/core/real.hpp"


namespace debrisflow {

class NeighbourSearch {
public:
    /// Cells are at least max(support, min_cell) wide (periodic axes: the support). Throws
    /// std::invalid_argument if a periodic axis is shorter than 3 supports.
    NeighbourSearch(const Domain& domain, double support, double min_cell = 0.0);

    /// Permutation that sorts points by cell (stable: equal cells keep their order).
    std::vector<std::uint32_t> sort_order(const Real* x, const Real* y, const Real* z, std::size_t n);

    /// Builds the cell index of points already sorted by sort_order().
    void build(const Real* x, const Real* y, const Real* z, std::size_t n);

    /// Slices per cell along x for n points in ncell cells: the mean number of points per cell
    /// rounded down to a power of two, from 1 to 16, so the slice table holds at most one entry
    /// per point and a key's cell is a shift away. With a fluid filling the grid at h = 1.73 dp a
    /// slice is about half a particle spacing wide, so a candidate range overshoots the chord by
    /// about a quarter spacing at each end.
    static int x_bins_for(std::size_t n, std::size_t ncell) {
        if (ncell == 0) return 1;
        const std::size_t most = std::max<std::size_t>(1, (UINT32_MAX - 1) / ncell);  // keys are 32-bit
        const std::size_t want = std::clamp<std::size_t>(n / ncell, 1, std::min<std::size_t>(16, most));
        int b = 1;
        while (2 * static_cast<std::size_t>(b) <= want) b *= 2;
        return b;
    }
    /// Slices per cell along x of the last sort_order()/build().
    int x_bins() const { return nbin_; }

    double support() const { return support_; }
    /// Memory held by the index [bytes].
    std::size_t bytes() const {
        return key_of_.size() * sizeof(std::uint32_t) + key_start_.size() * sizeof(std::uint32_t);
    }
    /// The forward axis of the half stencil: 2 (z, the default) or 1 (y). Rows run along x, so
    /// x cannot be one.
    void set_forward_axis(int axis) {
        if (axis != 1 && axis != 2) throw std::invalid_argument("neighbour search: forward axis must be y or z");
        forward_ = axis;
    }
    /// Points may have moved by up to `drift` since build() (e.g. the half step of a
    /// predictor-corrector); the x-window of each row is widened by it.
    void set_drift(double drift) { drift_ = static_cast<Real>(drift); }
    std::size_t cell_count() const { return static_cast<std::size_t>(nc_[0]) * nc_[1] * nc_[2]; }
    std::uint32_t cell_of_point(std::size_t i) const { return key_of_[i] >> nbin_log2_; }
    std::array<int, 3> cells_per_axis() const { return nc_; }
    /// Index range [begin, end) of the points in cell c (after build()).
    std::uint32_t cell_begin(std::uint32_t c) const { return key_start_[std::size_t(c) * nbin_]; }
    std::uint32_t cell_end(std::uint32_t c) const { return key_start_[std::size_t(c + 1) * nbin_]; }
    /// The (up to 27) cells around cell c, periodic images resolved; calls f(cell).
    template <class F> void for_each_adjacent_cell(std::uint32_t c, const F& f) const;

    template <class F>
    void for_each_neighbour(std::size_t i, const Real* x, const Real* y, const Real* z, const F& f) const;

    /// Half stencil: over all i, every unordered pair {i, j} within the support is visited
    /// exactly once (from the particle whose cell comes first along the forward axis, or the
    /// lower index in one row). The neighbours j of i lie in the cell slab of i along the
    /// forward axis or the next one (and along the other axes in i's slab or either next one).
    template <class F>
    void for_each_half_neighbour(std::size_t i, const Real* x, const Real* y, const Real* z, const F& f) const;

    /// The half stencil as candidate ranges, for vectorised pair loops: calls
    /// f(begin, end, qx, qy, qz) for every contiguous index range that can hold a half-stencil
    /// partner j of i (in i's own row only j > i), with q the position of i shifted by the
    /// periodic image of the range (so dx = qx - x[j]). Ranges are cut to the chord of the
    /// support sphere; the caller still screens r^2 < support^2. Same pairs as
    /// for_each_half_neighbour().
    template <class F>
    void for_each_half_range(std::size_t i, const Real* x, const Real* y, const Real* z, const F& f) const {
        const auto k = cell_coords(cell_of_point(i));
        for_each_range(k[0], k[1], k[2], x[i], y[i], z[i], i, true, static_cast<Real>(support_), f);
    }

    /// All j != i closer than `radius` (at most the cell size, see cell_size()).
    template <class F>
    void for_each_within(std::size_t i, double radius, const Real* x, const Real* y, const Real* z, const F& f) const {
        const auto k = cell_coords(cell_of_point(i));
        scan_rows(k[0], k[1], k[2], x[i], y[i], z[i], i, false, x, y, z, f, static_cast<Real>(radius));
    }
    /// Smallest cell edge [m].
    double cell_size() const {
        double c = 1e300;
        for (int a = 0; a < 3; ++a) c = std::min(c, domain_.length(a) / nc_[a]);
        return c;
    }

    /// Neighbours of an arbitrary point (probes, tests): f(j, dx, dy, dz, r2), no self-exclusion.
    template <class F>
    void for_each_point_neighbour(double px, double py, double pz, const Real* x, const Real* y,
                                  const Real* z, const F& f) const;

    /// Cell coordinate of a position along axis a (clamped into the grid).
    int cell_coord(double v, int a) const;
    /// Cell index of a point (clamped into the grid).
    std::uint32_t cell_index(Real x, Real y, Real z) const;
    /// (ix, iy, iz) of cell index c = ix + nx (iy + ny iz).
    std::array<int, 3> cell_coords(std::uint32_t c) const {
        const std::uint32_t nx = static_cast<std::uint32_t>(nc_[0]), ny = static_cast<std::uint32_t>(nc_[1]);
        return {static_cast<int>(c % nx), static_cast<int>((c / nx) % ny), static_cast<int>(c / (nx * ny))};
    }

private:
    struct Row {  // cells x0..x1 of one (y, z) row: one contiguous index range
        std::uint32_t base;  // cell index of x = 0 in the row
        int x0, x1;
        Real sx, sy, sz;     // the periodic shift of the row's images
        int ky, kz;          // the row's cell coordinates (after the periodic wrap)
        bool centre;         // the row through the particle's own cell
    };
    /// Sort key of a point in cell c (c = cx + nx (cy + ny cz)): c nbin + its x slice in the cell.
    std::uint32_t key_of(std::uint32_t c, int cx, Real x) const {
        const int s = x_slice(x) - cx * nbin_;
        return c * static_cast<std::uint32_t>(nbin_) + static_cast<std::uint32_t>(s < 0 ? 0 : s >= nbin_ ? nbin_ - 1 : s);
    }
    /// Global x slice of a coordinate (slices of all cells along x in a row, from domain lo).
    int x_slice(Real x) const {
        const Real t = (x - x_lo_) * slice_inv_;
        return t <= Real(-1) ? -1 : t >= Real(1 << 30) ? (1 << 30) : static_cast<int>(std::floor(t));
    }
    /// Slices for n points, and the key of every point.
    void compute_keys(const Real* x, const Real* y, const Real* z, std::size_t n);
    template <class F> void for_each_row(int cx, int cy, int cz, bool half, const F& f) const;
    Real gap_to_cell(Real v, int k, int a) const;
    template <class F>
    void for_each_range(int cx, int cy, int cz, Real px, Real py, Real pz, std::size_t self, bool half, Real radius,
                        const F& f) const;
    template <class F>
    void scan_rows(int cx, int cy, int cz, Real px, Real py, Real pz, std::size_t self, bool half, const Real* x,
                   const Real* y, const Real* z, const F& f, Real radius = 0) const;

    Domain domain_;
    double support_;
    std::array<int, 3> nc_{};
    std::array<double, 3> inv_cell_{};
    std::vector<std::uint32_t> key_of_;    // sort key of each point (cell and x slice)
    std::vector<std::uint32_t> key_start_; // first point of each key; cell c starts at key c nbin
    int nbin_ = 1;                          // x slices per cell (a power of two)
    int nbin_log2_ = 0;
    Real x_lo_ = 0, slice_inv_ = 1;         // slices along x: (x - x_lo) slice_inv
    Real drift_ = 0;
    int forward_ = 2;
};

// ---- inline implementation ------------------------------------------------------------------

template <class F>
void NeighbourSearch::for_each_row(int cx, int cy, int cz, bool half, const F& f) const {
    const int nx = nc_[0], ny = nc_[1], nz = nc_[2];
    // Rows run along x; the outer loop walks the half stencil's forward axis (z or y), the inner
    // the other one. Half stencil: (outer, inner) = (0, 0), (0, +1), (+1, -1..+1).
    const bool z_outer = forward_ == 2;
    for (int d_out = half ? 0 : -1; d_out <= 1; ++d_out)
        for (int d_in = (half && d_out == 0) ? 0 : -1; d_in <= 1; ++d_in) {
            const int dz = z_outer ? d_out : d_in, dy = z_outer ? d_in : d_out;
            const bool centre = dz == 0 && dy == 0;
            int kz = cz + dz, ky = cy + dy;
            Real sz = 0, sy = 0;
            if (kz < 0 || kz >= nz) {
                if (!domain_.periodic[2]) continue;
                sz = static_cast<Real>(kz < 0 ? -domain_.length(2) : domain_.length(2));
                kz = (kz + nz) % nz;
            }
            if (ky < 0 || ky >= ny) {
                if (!domain_.periodic[1]) continue;
                sy = static_cast<Real>(ky < 0 ? -domain_.length(1) : domain_.length(1));
                ky = (ky + ny) % ny;
            }
            const std::uint32_t base = static_cast<std::uint32_t>((kz * ny + ky) * nx);
            const int x0 = cx - 1, x1 = cx + 1;
            const int lo = x0 < 0 ? 0 : x0, hi = x1 >= nx ? nx - 1 : x1;
            f(Row{base, lo, hi, 0, sy, sz, ky, kz, centre});
            if (domain_.periodic[0]) {
                const Real lx = static_cast<Real>(domain_.length(0));
                if (x0 < 0) f(Row{base, nx - 1, nx - 1, -lx, sy, sz, ky, kz, centre});
                if (x1 >= nx) f(Row{base, 0, 0, lx, sy, sz, ky, kz, centre});
            }
        }
}

// Distance from v to the extent [lo, hi] of cell k along axis a, widened by the drift and a
// rounding margin (points are binned in single precision); the edge cells of a non-periodic
// axis also hold the points clamped into them, so they reach out.
inline Real NeighbourSearch::gap_to_cell(Real v, int k, int a) const {
    const double w = domain_.length(a) / nc_[a];
    const bool open_lo = k == 0 && !domain_.periodic[a], open_hi = k == nc_[a] - 1 && !domain_.periodic[a];
    const Real lo = static_cast<Real>(domain_.lo[a] + (k - 1e-3) * w) - drift_;
    const Real hi = static_cast<Real>(domain_.lo[a] + (k + 1 + 1e-3) * w) + drift_;
    if (v < lo && !open_lo) return lo - v;
    if (v > hi && !open_hi) return v - hi;
    return 0;
}

template <class F>
void NeighbourSearch::for_each_range(int cx, int cy, int cz, Real px, Real py, Real pz, std::size_t self, bool half,
                                     Real radius, const F& f) const {
    const Real r2 = radius * radius;
    const std::uint32_t* start = key_start_.data();
    const std::uint32_t nbin = static_cast<std::uint32_t>(nbin_);
    for_each_row(cx, cy, cz, half, [&](const Row& row) DEBRISFLOW_INLINE {
        // Shifting the point by -shift equals shifting the candidates by +shift.
        const Real qx = px - row.sx, qy = py - row.sy, qz = pz - row.sz;
        // Only the chord of the support sphere through the row's (y, z) cell can hold
        // neighbours: |x_j - q_x| < sqrt(radius^2 - d^2), d the (y, z) distance to the cell
        // (plus a rounding margin; points are binned at their build-time x, hence the drift).
        // The range is the x slices the chord touches.
        const Real gy = gap_to_cell(qy, row.ky, 1), gz = gap_to_cell(qz, row.kz, 2);
        const Real c2 = r2 - gy * gy - gz * gz;
        if (c2 <= 0) return;
        const Real reach = std::sqrt(c2) + Real(1e-3) * radius + drift_;
        const int s_lo = row.x0 * nbin_, s_hi = (row.x1 + 1) * nbin_ - 1;
        const int s0 = std::clamp(x_slice(qx - reach), s_lo, s_hi), s1 = std::clamp(x_slice(qx + reach), s_lo, s_hi);
        std::uint32_t first = start[row.base * nbin + static_cast<std::uint32_t>(s0)];
        const std::uint32_t last = start[row.base * nbin + static_cast<std::uint32_t>(s1) + 1];
        if (half && row.centre && first <= self) first = static_cast<std::uint32_t>(self + 1);  // pairs j > i
        if (first < last) f(first, last, qx, qy, qz);
    });
}

template <class F>
void NeighbourSearch::scan_rows(int cx, int cy, int cz, Real px, Real py, Real pz, std::size_t self, bool half,
                                const Real* x, const Real* y, const Real* z, const F& f, Real radius) const {
    // radius 0: the kernel support
    const Real rad = radius > 0 ? radius : static_cast<Real>(support_);
    const Real s2 = rad * rad;
    // Candidates are screened branch-free into a small buffer (the hit pattern is irregular, so
    // a branch per candidate mispredicts often), then the hits are handed to f.
    constexpr std::uint32_t kChunk = 64;
    std::uint32_t hit[kChunk];
    Real hx[kChunk], hy[kChunk], hz[kChunk], hr2[kChunk];
    for_each_range(cx, cy, cz, px, py, pz, self, half, rad,
                   [&](std::uint32_t first, std::uint32_t last, Real qx, Real qy, Real qz) DEBRISFLOW_INLINE {
        for (std::uint32_t j0 = first; j0 < last; j0 += kChunk) {
            const std::uint32_t j1 = j0 + kChunk < last ? j0 + kChunk : last;
            std::uint32_t n = 0;
            for (std::uint32_t j = j0; j < j1; ++j) {
                const Real dx = qx - x[j], dy = qy - y[j], dz = qz - z[j];
                const Real r2 = dx * dx + dy * dy + dz * dz;
                hit[n] = j;
                hx[n] = dx;
                hy[n] = dy;
                hz[n] = dz;
                hr2[n] = r2;
                n += static_cast<std::uint32_t>((r2 < s2) & (j != self));
            }
            for (std::uint32_t k = 0; k < n; ++k) f(static_cast<std::size_t>(hit[k]), hx[k], hy[k], hz[k], hr2[k]);
        }
    });
}

template <class F>
void NeighbourSearch::for_each_neighbour(std::size_t i, const Real* x, const Real* y, const Real* z,
                                         const F& f) const {
    const auto k = cell_coords(cell_of_point(i));
    scan_rows(k[0], k[1], k[2], x[i], y[i], z[i], i, false, x, y, z, f);
}

template <class F>
void NeighbourSearch::for_each_half_neighbour(std::size_t i, const Real* x, const Real* y, const Real* z,
                                              const F& f) const {
    const auto k = cell_coords(cell_of_point(i));
    scan_rows(k[0], k[1], k[2], x[i], y[i], z[i], i, true, x, y, z, f);
}

template <class F>
void NeighbourSearch::for_each_point_neighbour(double px, double py, double pz, const Real* x,
                                               const Real* y, const Real* z, const F& f) const {
    scan_rows(cell_coord(px, 0), cell_coord(py, 1), cell_coord(pz, 2), static_cast<Real>(px),
              static_cast<Real>(py), static_cast<Real>(pz), static_cast<std::size_t>(-1), false, x, y, z, f);
}

template <class F>
void NeighbourSearch::for_each_adjacent_cell(std::uint32_t c, const F& f) const {
    const int nx = nc_[0], ny = nc_[1], nz = nc_[2];
    const auto [cx, cy, cz] = cell_coords(c);
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                int k[3] = {cx + dx, cy + dy, cz + dz};
                bool ok = true;
                for (int a = 0; a < 3; ++a) {
                    if (k[a] >= 0 && k[a] < nc_[a]) continue;
                    if (!domain_.periodic[a]) { ok = false; break; }
                    k[a] = (k[a] + nc_[a]) % nc_[a];
                }
                if (ok) f(static_cast<std::uint32_t>((k[2] * ny + k[1]) * nx + k[0]));
            }
    (void)nz;
}

}  // namespace debrisflow

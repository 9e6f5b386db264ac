#pragma once
// Cell-linked-list neighbour search over caller-owned coordinate arrays
// (interface in the spirit of CompactNSearch: the caller keeps the data, the search keeps cells).
//
// The cells form a lattice over the domain, at least one kernel support wide, so the neighbours
// of a particle lie in the 27 cells around its own. Only the occupied cells are stored (a sparse
// grid): memory and work grow with the cells the points occupy, not with the domain, and cell
// keys are 64-bit (a domain of up to 2^21 cells per axis). Occupied cells are numbered in the
// order of their lattice key (z, then y, then x), so the cells x-1, x, x+1 of one (y, z) row are
// consecutive in storage whenever they exist. Usage per step:
//   1. order = search.sort_order(x, y, z, n);  the caller permutes all its arrays by `order`
//      (cell-ordered storage: the particles of one cell, and of consecutive cells along x, are
//      contiguous; inside a cell they are ordered by x slice (each cell is cut into x_bins()
//      slices along x), so the part of a row within the support along x is two table lookups);
//   2. search.build(x, y, z, n) on the sorted arrays;
//   3. search.for_each_neighbour(i, x, y, z, f) calls f(j, dx, dy, dz, r2) for every j != i with
//      r2 = |x_i - x_j|^2 < support^2, where (dx, dy, dz) = x_i - x_j with the periodic image.
// Periodic axes need at least 3 cells (length >= 3 supports) so no image is visited twice.
// Points outside the domain along an open axis are binned into its edge cells.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "debrisflow/core/domain.hpp"
#include "debrisflow/core/force_inline.hpp"
#include "debrisflow/core/real.hpp"

namespace debrisflow {

class NeighbourSearch {
public:
    /// Cells are at least max(support, min_cell) wide (periodic axes: the support). Throws
    /// std::invalid_argument if a periodic axis is shorter than 3 supports or an axis needs more
    /// than 2^21 cells.
    NeighbourSearch(const Domain& domain, double support, double min_cell = 0.0);

    /// Permutation that sorts points by cell (stable: equal cells keep their order). The vector
    /// is the search's own, reused from call to call (no allocation once it has grown).
    const std::vector<std::uint32_t>& sort_order(const Real* x, const Real* y, const Real* z, std::size_t n);

    /// Builds the cell index of points already sorted by sort_order().
    void build(const Real* x, const Real* y, const Real* z, std::size_t n);
    /// Frees what only sort_order() needs (an index built once and kept, e.g. of walls).
    void release_sort_buffers() {
        for (auto* v : {&rank_, &by_key_, &order_, &count_}) std::vector<std::uint32_t>().swap(*v);
    }

    /// Slices per cell along x for n points in ncell occupied cells: the mean number of points
    /// per cell rounded down to a power of two, from 1 to 16, so the slice table holds at most
    /// one entry per point and a key's cell is a shift away. With a fluid filling a cell at
    /// h = 1.73 dp a slice is about a quarter of a particle spacing wide.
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
    std::size_t bytes() const;
    /// The forward axis of the half stencil: 2 (z, the default) or 1 (y). Rows run along x, so
    /// x cannot be one.
    void set_forward_axis(int axis) {
        if (axis != 1 && axis != 2) throw std::invalid_argument("neighbour search: forward axis must be y or z");
        forward_ = axis;
    }
    /// Points may have moved by up to `drift` since build() (e.g. the half step of a
    /// predictor-corrector); the x-window of each row is widened by it.
    void set_drift(double drift) { drift_ = static_cast<Real>(drift); }
    double drift() const { return drift_; }
    /// Occupied cells (after sort_order()/build()), numbered 0.. in lattice-key order.
    std::size_t cell_count() const { return cells_.size(); }
    std::uint32_t cell_of_point(std::size_t i) const { return key_of_[i] >> nbin_log2_; }
    /// The lattice dimensions.
    std::array<int, 3> cells_per_axis() const { return nc_; }
    /// Lattice coordinates (ix, iy, iz) of occupied cell c.
    std::array<int, 3> cell_coords(std::uint32_t c) const { return lattice_coords(cells_[c]); }
    /// Index range [begin, end) of the points in occupied cell c (after build()).
    std::uint32_t cell_begin(std::uint32_t c) const { return key_start_[std::size_t(c) * nbin_]; }
    std::uint32_t cell_end(std::uint32_t c) const { return key_start_[std::size_t(c + 1) * nbin_]; }
    /// The occupied cells among the (up to 27) around occupied cell c, itself included,
    /// periodic images resolved; calls f(cell).
    template <class F> void for_each_adjacent_cell(std::uint32_t c, const F& f) const;

    /// The rows of the stencil around one cell, looked up once per cell: a caller that visits
    /// the particles of a cell one after the other keeps a RowCache per thread and passes it, so
    /// the cell lattice is searched once per cell, not once per particle.
    struct RowCell {
        std::uint32_t id;  // occupied cell
        int kx;            // its lattice x
        Real sx;           // periodic shift of its image along x
    };
    struct Row {
        RowCell cell[3];
        int n;
        Real sy, sz;  // periodic shifts of the row's image
        // the row's cell extent across x (widened by the drift and a rounding margin; the edge
        // cells of an open axis reach out to infinity: they hold the points clamped into them)
        Real ylo, yhi, zlo, zhi;
        bool centre;  // the row through the particle's own cell
    };
    struct RowCache {
        std::uint64_t key = UINT64_MAX;  // lattice key of the cached cell
        bool half = false;
        Row row[9];
        int n = 0;
    };
    /// What a scan takes of the row through the particle's own cell: the points after it in
    /// storage (the half stencil: each pair within one index once) or all of them.
    enum class Centre : std::uint8_t { After, All };

    template <class F>
    void for_each_neighbour(std::size_t i, const Real* x, const Real* y, const Real* z, const F& f) const {
        RowCache cache;
        scan_rows(rows_for_point(i, false, cache), x[i], y[i], z[i], i, Centre::All, x, y, z, f);
    }

    /// Half stencil: over all i, every unordered pair {i, j} within the support is visited
    /// exactly once (from the particle whose cell comes first along the forward axis, or the
    /// lower index in one row). The neighbours j of i lie in the cell slab of i along the
    /// forward axis or the next one (and along the other axes in i's slab or either next one).
    template <class F>
    void for_each_half_neighbour(std::size_t i, const Real* x, const Real* y, const Real* z, const F& f) const {
        RowCache cache;
        scan_rows(rows_for_point(i, true, cache), x[i], y[i], z[i], i, Centre::After, x, y, z, f);
    }

    /// The half stencil as candidate ranges, for vectorised pair loops: calls
    /// f(begin, end, qx, qy, qz) for every contiguous index range that can hold a half-stencil
    /// partner j of i (in i's own row only j > i), with q the position of i shifted by the
    /// periodic image of the range (so dx = qx - x[j]). Ranges are cut to the chord of the
    /// support sphere; the caller still screens r^2 < support^2. Same pairs as
    /// for_each_half_neighbour().
    template <class F>
    void for_each_half_range(std::size_t i, const Real* x, const Real* y, const Real* z, RowCache& cache, const F& f) const {
        for_each_range(rows_for_point(i, true, cache), x[i], y[i], z[i], i, Centre::After, static_cast<Real>(support_), f);
    }
    /// The whole stencil of a point of another index binned in lattice cell `cell`: the
    /// candidate ranges of this index's points within the support of (px, py, pz).
    template <class F>
    void for_each_range_at(const std::array<int, 3>& cell, Real px, Real py, Real pz, RowCache& cache, const F& f) const {
        for_each_range(rows_at(cell, false, cache), px, py, pz, static_cast<std::size_t>(-1), Centre::All,
                       static_cast<Real>(support_), f);
    }
    template <class F>
    void for_each_half_range(std::size_t i, const Real* x, const Real* y, const Real* z, const F& f) const {
        RowCache cache;
        for_each_half_range(i, x, y, z, cache, f);
    }

    /// All j != i closer than `radius` (at most the cell size, see cell_size()).
    template <class F>
    void for_each_within(std::size_t i, double radius, const Real* x, const Real* y, const Real* z, const F& f) const {
        RowCache cache;
        scan_rows(rows_for_point(i, false, cache), x[i], y[i], z[i], i, Centre::All, x, y, z, f, static_cast<Real>(radius));
    }
    /// Smallest cell edge [m].
    double cell_size() const {
        double c = 1e300;
        for (int a = 0; a < 3; ++a) c = std::min(c, domain_.length(a) / nc_[a]);
        return c;
    }

    /// Neighbours of an arbitrary point (probes, tests, another set's particles) closer than
    /// `radius` (0: the support; at most the cell size): f(j, dx, dy, dz, r2), no self-exclusion.
    template <class F>
    void for_each_point_neighbour(double px, double py, double pz, const Real* x, const Real* y, const Real* z,
                                  const F& f, RowCache* cache = nullptr, double radius = 0.0) const {
        RowCache local;
        RowCache& c = cache ? *cache : local;
        const std::array<int, 3> k{cell_coord(px, 0), cell_coord(py, 1), cell_coord(pz, 2)};
        scan_rows(rows_at(k, false, c), static_cast<Real>(px), static_cast<Real>(py), static_cast<Real>(pz),
                  static_cast<std::size_t>(-1), Centre::All, x, y, z, f, static_cast<Real>(radius));
    }
    /// The candidate ranges of the full stencil around an arbitrary point within `radius` (at
    /// most the cell size): f(begin, end, qx, qy, qz) as for for_each_half_range().
    template <class F>
    void for_each_point_range(double px, double py, double pz, double radius, RowCache& cache, const F& f) const {
        const std::array<int, 3> k{cell_coord(px, 0), cell_coord(py, 1), cell_coord(pz, 2)};
        for_each_range(rows_at(k, false, cache), static_cast<Real>(px), static_cast<Real>(py), static_cast<Real>(pz),
                       static_cast<std::size_t>(-1), Centre::All, static_cast<Real>(radius), f);
    }

    /// Cell coordinate of a position along axis a (clamped into the lattice).
    int cell_coord(double v, int a) const;

private:
    std::uint64_t lattice_key(int ix, int iy, int iz) const {
        return (static_cast<std::uint64_t>(iz) * static_cast<std::uint64_t>(nc_[1]) + static_cast<std::uint64_t>(iy)) *
                   static_cast<std::uint64_t>(nc_[0]) +
               static_cast<std::uint64_t>(ix);
    }
    std::array<int, 3> lattice_coords(std::uint64_t key) const {
        const std::uint64_t nx = static_cast<std::uint64_t>(nc_[0]), ny = static_cast<std::uint64_t>(nc_[1]);
        return {static_cast<int>(key % nx), static_cast<int>((key / nx) % ny), static_cast<int>(key / (nx * ny))};
    }
    std::uint64_t lattice_key_of_point(Real x, Real y, Real z) const {
        return lattice_key(cell_coord(x, 0), cell_coord(y, 1), cell_coord(z, 2));
    }
    /// The occupied cell of a lattice key, or UINT32_MAX (open addressing, linear probing).
    std::uint32_t find_cell(std::uint64_t key) const {
        const std::size_t mask = table_keys_.size() - 1;
        for (std::size_t s = hash_slot(key) & mask;; s = (s + 1) & mask) {
            if (table_keys_[s] == key) return table_ids_[s];
            if (table_keys_[s] == kEmpty) return UINT32_MAX;
        }
    }
    std::size_t hash_slot(std::uint64_t key) const {
        return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - table_bits_));
    }
    /// Inserts key (id = the next provisional number) unless present; returns its id.
    std::uint32_t insert_cell(std::uint64_t key);
    void reset_table(std::size_t expected_cells);
    /// Sort key of a point in occupied cell c at lattice x cx: c nbin + its x slice in the cell.
    std::uint32_t key_of(std::uint32_t c, int cx, Real x) const {
        const int s = x_slice(x) - cx * nbin_;
        return c * static_cast<std::uint32_t>(nbin_) + static_cast<std::uint32_t>(s < 0 ? 0 : s >= nbin_ ? nbin_ - 1 : s);
    }
    /// Global x slice of a coordinate (slices of all cells along x in a row, from domain lo).
    int x_slice(Real x) const {
        const Real t = (x - x_lo_) * slice_inv_;
        return t <= Real(-1) ? -1 : t >= Real(1 << 30) ? (1 << 30) : static_cast<int>(std::floor(t));
    }
    const RowCache& rows_for_point(std::size_t i, bool half, RowCache& cache) const {
        return rows_at(cell_coords(cell_of_point(i)), half, cache);
    }
    /// The rows of the (half) stencil around lattice cell k, from the cache if it holds them.
    const RowCache& rows_at(const std::array<int, 3>& k, bool half, RowCache& cache) const;
    /// The extent [lo, hi] of lattice cell k along axis a with a rounding margin (points are
    /// binned in single precision); the edge cells of an open axis reach out (to +-infinity).
    std::pair<Real, Real> cell_extent(int k, int a) const;
    template <class F>
    void for_each_range(const RowCache& rows, Real px, Real py, Real pz, std::size_t self, Centre centre, Real radius,
                        const F& f) const;
    template <class F>
    void scan_rows(const RowCache& rows, Real px, Real py, Real pz, std::size_t self, Centre centre, const Real* x,
                   const Real* y, const Real* z, const F& f, Real radius = 0) const;

    static constexpr std::uint64_t kEmpty = UINT64_MAX;
    Domain domain_;
    double support_;
    std::array<int, 3> nc_{};
    std::array<double, 3> inv_cell_{};
    std::vector<std::uint32_t> key_of_;    // sort key of each point (occupied cell and x slice)
    std::vector<std::uint32_t> key_start_; // first point of each key; cell c starts at key c nbin
    std::vector<std::uint64_t> cells_;     // lattice key of each occupied cell, ascending
    std::vector<std::uint64_t> table_keys_;  // hash table: lattice key -> occupied cell
    std::vector<std::uint32_t> table_ids_;
    int table_bits_ = 0;
    std::vector<std::uint32_t> rank_, by_key_;  // sort_order(): provisional cell number -> occupied cell
    std::vector<std::uint32_t> order_, count_;  // sort_order()'s result and counting buffer
    int nbin_ = 1;                          // x slices per cell (a power of two)
    int nbin_log2_ = 0;
    Real x_lo_ = 0, slice_inv_ = 1;         // slices along x: (x - x_lo) slice_inv
    Real drift_ = 0;
    int forward_ = 2;
};

// ---- inline implementation ------------------------------------------------------------------

template <class F>
void NeighbourSearch::for_each_range(const RowCache& rows, Real px, Real py, Real pz, std::size_t self, Centre centre,
                                     Real radius, const F& f) const {
    const Real r2 = radius * radius;
    const std::uint32_t* start = key_start_.data();
    const std::uint32_t nbin = static_cast<std::uint32_t>(nbin_);
    for (int r = 0; r < rows.n; ++r) {
        const Row& row = rows.row[r];
        // Shifting the point by -shift equals shifting the candidates by +shift.
        const Real qy = py - row.sy, qz = pz - row.sz;
        // Only the chord of the support sphere through the row's (y, z) cell can hold
        // neighbours: |x_j - q_x| < sqrt(radius^2 - d^2), d the (y, z) distance to the cell
        // (plus a rounding margin; points are binned at their build-time x, hence the drift).
        // In each cell of the row the range is the x slices the chord touches; the ranges of
        // consecutive cells with the same image join into one.
        const Real gy = std::max({Real(0), row.ylo - drift_ - qy, qy - row.yhi - drift_});
        const Real gz = std::max({Real(0), row.zlo - drift_ - qz, qz - row.zhi - drift_});
        const Real c2 = r2 - gy * gy - gz * gz;
        if (c2 <= 0) continue;
        const Real reach = std::sqrt(c2) + Real(1e-3) * radius + drift_;
        std::uint32_t run_first = 0, run_last = 0;
        Real run_sx = 0;
        bool open = false;
        auto emit = [&]() DEBRISFLOW_INLINE {
            if (!open) return;
            open = false;
            std::uint32_t first = run_first;
            if (row.centre && centre == Centre::After && first <= self) first = static_cast<std::uint32_t>(self + 1);  // j > i
            if (first < run_last) f(first, run_last, px - run_sx, qy, qz);
        };
        for (int k = 0; k < row.n; ++k) {
            const RowCell& cell = row.cell[k];
            const Real qx = px - cell.sx;
            const int s_lo = cell.kx * nbin_, s_hi = s_lo + nbin_ - 1;
            const int a0 = x_slice(qx - reach), a1 = x_slice(qx + reach);
            // the edge cells of an open x axis hold the points beyond it too
            const bool open_lo = cell.kx == 0 && !domain_.periodic[0], open_hi = cell.kx == nc_[0] - 1 && !domain_.periodic[0];
            if ((a1 < s_lo && !open_lo) || (a0 > s_hi && !open_hi)) continue;
            const int s0 = std::clamp(a0, s_lo, s_hi), s1 = std::clamp(a1, s_lo, s_hi);
            const std::uint32_t base = cell.id * nbin;
            const std::uint32_t first = start[base + static_cast<std::uint32_t>(s0 - s_lo)];
            const std::uint32_t last = start[base + static_cast<std::uint32_t>(s1 - s_lo) + 1];
            if (open && run_sx == cell.sx && run_last == first) {
                run_last = last;
                continue;
            }
            emit();
            run_first = first;
            run_last = last;
            run_sx = cell.sx;
            open = true;
        }
        emit();
    }
}

template <class F>
void NeighbourSearch::scan_rows(const RowCache& rows, Real px, Real py, Real pz, std::size_t self, Centre centre,
                                const Real* x, const Real* y, const Real* z, const F& f, Real radius) const {
    // radius 0: the kernel support
    const Real rad = radius > 0 ? radius : static_cast<Real>(support_);
    const Real s2 = rad * rad;
    // Candidates are screened branch-free into a small buffer (the hit pattern is irregular, so
    // a branch per candidate mispredicts often), then the hits are handed to f.
    constexpr std::uint32_t kChunk = 64;
    std::uint32_t hit[kChunk];
    Real hx[kChunk], hy[kChunk], hz[kChunk], hr2[kChunk];
    for_each_range(rows, px, py, pz, self, centre, rad,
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
void NeighbourSearch::for_each_adjacent_cell(std::uint32_t c, const F& f) const {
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
                if (!ok) continue;
                const std::uint32_t id = find_cell(lattice_key(k[0], k[1], k[2]));
                if (id != UINT32_MAX) f(id);
            }
}

}  // namespace debrisflow

#pragma once
// How much memory a case needs, estimated before anything large is allocated, and the limit a
// run is held to (`--max-memory`, default: the memory available). A case above the limit is
// refused at load with the dp that would fit, instead of ending in std::bad_alloc after tens
// of seconds with the machine swapping.
//
// The bytes per particle are measured with `debrisflow bench` (2026-12-16, docs/performance.md
// "Memory"): the static boundary store holds 37 bytes per boundary particle (fields and grid);
// a step works on the fluid and copies of the boundary within reach of it (at most 1.5 x the
// fluid on terrain, at most every boundary particle) at 175 bytes each (fields, work arrays,
// grids); particles as built take 43 bytes each until the solver has them; the maps take
// 9 doubles per cell.
#include <cstdint>
#include <functional>
#include <string>

namespace debrisflow {

struct CaseDefinition;

/// The particles and cells a case makes at a given dp (doubles: a count at a tiny dp can pass
/// 2^64 before it is refused).
struct ParticleCounts {
    double fluid = 0, boundary = 0;
    double grid_cells = 0;  // columns of a terrain case (the column grid and the maps)
    double map_bytes = 0;   // rasters and maps [bytes]
};

struct MemoryEstimate {
    double fluid = 0, boundary = 0;
    double run_bytes = 0;         // while it runs
    double setup_peak_bytes = 0;  // while the particles are built and handed to the solver
};

/// The memory model (the constants above) applied to particle counts.
MemoryEstimate estimate_memory(const ParticleCounts& n);
/// The same for a loaded case with the particle counts as built.
MemoryEstimate estimate_memory(const CaseDefinition& c, std::size_t fluid, std::size_t boundary);

/// Memory available to a new process [bytes]: MemAvailable of /proc/meminfo (0 if unknown).
double memory_available_bytes();

/// "8G", "512M", "2.5GiB", "1e9" (bytes) -> bytes; throws std::invalid_argument naming `option`.
double parse_memory_size(const std::string& text, const std::string& option);

/// "1.50 GiB" (binary units).
std::string format_bytes(double bytes);

/// The limit a load is held to: `max_bytes` if > 0, else the memory available.
double memory_limit_or_available(double max_bytes);

/// Throws CaseError naming `file`, numerics.dp, the particle counts, the estimate and the
/// smallest dp that fits, when the set-up peak at `dp` exceeds `limit_bytes` or the particle
/// count passes what the engine indexes (32-bit particle indices). `counts_at` gives the counts
/// at any dp (the estimate is searched for the dp that fits).
void check_memory(const std::string& file, double dp, const std::function<ParticleCounts(double)>& counts_at,
                  double limit_bytes);

}  // namespace debrisflow

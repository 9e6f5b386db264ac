#pragma once
// Result files. Everything is written atomically: to "<path>.tmp", then renamed, so a reader
// (or an interrupted run) never sees a half-written file.
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/core/particles.hpp"
#include "debrisflow/core/real.hpp"

namespace debrisflow {

/// Writes text to path atomically.
void write_file_atomic(const std::string& path, const std::string& text);

/// A text file streamed to "<path>.tmp" and renamed onto path by commit().
/// Without commit() the temporary file is removed.
class AtomicTextFile {
public:
    explicit AtomicTextFile(std::string path);
    ~AtomicTextFile();
    std::ofstream& stream() { return out_; }
    /// Puts what has been written so far at the path (atomically) and goes on writing.
    void publish();
    void commit();

private:
    std::string path_, tmp_;
    std::ofstream out_;
    bool done_ = false;
};

/// Particle snapshot as VTK XML PolyData (.vtp, binary, zlib-compressed), written with the VTK
/// library; point data: velocity, density, pressure, mu_eff, strain_rate, kind, body, id.
void write_particles_vtp(const std::string& path, const ParticleSet& ps, const RealArray& mu_eff,
                         const RealArray& strain_rate);

/// ParaView collection file listing (time, relative file) pairs.
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries);

}  // namespace debrisflow

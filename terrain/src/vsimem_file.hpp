#pragma once
// A GDAL in-memory file (/vsimem/) for a driver to write and the one atomic writer
// (core/atomic_file.hpp) to put on disk: GDAL never writes a result file itself, so a full
// disk leaves neither a 0-byte file under a final name nor a driver's temporary file behind,
// and its failure is one WriteError naming the file and the reason (private to terrain).
#include <atomic>
#include <string>
#include <string_view>

#include <cpl_vsi.h>

#include "debrisflow/core/atomic_file.hpp"

namespace debrisflow {

class VsiMemFile {
public:
    /// A new name in /vsimem/ ending in `ext` (".tif", ".gpkg", ...: drivers go by it).
    explicit VsiMemFile(const std::string& ext) {
        static std::atomic<unsigned long> counter{0};
        name_ = "/vsimem/debrisflow_" + std::to_string(++counter) + ext;
    }
    ~VsiMemFile() { VSIUnlink(name_.c_str()); }
    VsiMemFile(const VsiMemFile&) = delete;
    VsiMemFile& operator=(const VsiMemFile&) = delete;
    const std::string& name() const { return name_; }
    /// Writes what the driver wrote (the dataset must be closed) to `path`, atomically.
    void save(const std::string& path) const {
        vsi_l_offset size = 0;
        GByte* bytes = VSIGetMemFileBuffer(name_.c_str(), &size, FALSE);
        if (!bytes) throw WriteError(path + ": the GDAL driver wrote nothing");
        write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes), static_cast<std::size_t>(size)));
    }

private:
    std::string name_;
};

}  // namespace debrisflow

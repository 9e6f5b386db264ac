#pragma once
// The one way a file reaches the disk: written under a temporary name ("<path>.tmp"), checked
// at every write and at the close, and renamed onto its name only then, so a reader (or a run
// that was killed, or a disk that filled) never finds a half-written file under a final name.
// Libraries that write files themselves (GDAL, HDF5, VTK, cairo) write to memory and hand
// their bytes to write_file_atomic(). A failed write removes the temporary file and throws
// WriteError naming the path and the system's reason ("No space left on device: disk full").
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace debrisflow {

/// An output that could not be written (disk full, quota, file size limit, permissions).
class WriteError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// "PATH: cannot write (No space left on device: the disk is full)" for errno `err`.
std::string write_failure(const std::string& path, int err);

/// Writes bytes to path atomically; throws WriteError.
void write_file_atomic(const std::string& path, std::string_view bytes);

/// A text file streamed to "<path>.tmp" and renamed onto path by commit(); throws WriteError
/// when a write fails. Without commit() the temporary file is removed.
class AtomicTextFile {
public:
    explicit AtomicTextFile(std::string path);
    ~AtomicTextFile();
    std::ofstream& stream() { return out_; }
    /// Puts what has been written so far at the path (atomically) and goes on writing.
    void publish();
    void commit();

private:
    void check(const char* what);
    std::string path_, tmp_;
    std::ofstream out_;
    bool done_ = false;
};

}  // namespace debrisflow

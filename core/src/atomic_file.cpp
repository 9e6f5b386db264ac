#include "debrisflow/core/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

namespace debrisflow {

namespace fs = std::filesystem;

std::string write_failure(const std::string& path, int err) {
    std::string why = err ? std::strerror(err) : "unknown error";
    if (err == ENOSPC) why += ": the disk is full";
    else if (err == EDQUOT) why += ": the disk quota is used up";
    else if (err == EFBIG) why += ": over the file-size limit (disk or ulimit -f)";
    else if (err == ENOENT) why += ": its folder does not exist; create it or give another path";
    else if (err == EACCES || err == EROFS) why += ": the folder is not writable; give another path";
    return path + ": cannot write (" + why + "); no partial file is left under this name";
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
    const std::string tmp = path + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw WriteError(write_failure(path, errno));
    int err = 0;
    for (std::size_t done = 0; done < bytes.size() && !err;) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) err = n < 0 ? errno : EIO;
        else done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0 && !err) err = errno;
    if (err) {
        ::unlink(tmp.c_str());
        throw WriteError(write_failure(path, err));
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        ::unlink(tmp.c_str());
        throw WriteError(path + ": cannot rename the written file onto its name (" + ec.message() + ")");
    }
}

AtomicTextFile::AtomicTextFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp"), out_(tmp_) {
    if (!out_) throw WriteError(write_failure(path_, errno));
}

AtomicTextFile::~AtomicTextFile() {
    if (!done_) {
        out_.close();
        std::error_code ec;
        fs::remove(tmp_, ec);
    }
}

void AtomicTextFile::check(const char* what) {
    if (out_) return;
    const int err = errno;
    out_.close();
    std::error_code ec;
    fs::remove(tmp_, ec);
    done_ = true;  // nothing left to remove
    throw WriteError(write_failure(path_, err) + " (" + what + ")");
}

void AtomicTextFile::publish() {
    out_.flush();
    check("while publishing");
    const std::string pub = path_ + ".pub";
    std::error_code ec;
    fs::copy_file(tmp_, pub, fs::copy_options::overwrite_existing, ec);
    if (!ec) fs::rename(pub, path_, ec);
    if (ec) {
        const int err = ec.value();
        fs::remove(pub, ec);
        throw WriteError(write_failure(path_, err));
    }
}

void AtomicTextFile::commit() {
    out_.flush();
    check("at the end");
    out_.close();
    check("at the close");
    std::error_code ec;
    fs::rename(tmp_, path_, ec);
    if (ec) throw WriteError(path_ + ": cannot rename the written file onto its name (" + ec.message() + ")");  // the destructor removes tmp_
    done_ = true;
}

}  // namespace debrisflow

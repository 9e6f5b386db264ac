#include "debrisflow/scenarios/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace debrisflow {

FolderLock::FolderLock(const std::string& dir, const std::string& name, const std::string& what) {
    std::filesystem::create_directories(dir);
    const std::string path = (std::filesystem::path(dir) / name).string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
        throw std::runtime_error(dir + ": cannot write in " + what + " (" + std::strerror(errno) + ": its lock file " + path +
                                 " cannot be made); choose a folder you can write to");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        char buf[32] = {0};
        const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
        ::close(fd_);
        fd_ = -1;
        const std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("?");
        throw std::runtime_error(dir + ": " + what + " is being written by another process (pid " + holder +
                                 ", lock " + path + "); wait for it to end or stop it, then run again");
    }
    // the holder's pid for the message (best effort: without it the lock holds, the message says "?")
    const std::string pid = std::to_string(::getpid());
    if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, pid.data(), pid.size(), 0);
}

FolderLock::~FolderLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace debrisflow

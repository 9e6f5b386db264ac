#pragma once
// One writer per output folder: an exclusive advisory lock (flock) on a lock file in the folder,
// held for the life of the object. The kernel releases it when the holder ends, however it ends
// (kill -9 included), so a stale lock file never blocks; the file holds the holder's pid for the
// message another writer gets.
#include <string>

namespace debrisflow {

class FolderLock {
public:
    /// Takes the lock `dir`/`name` (creating dir); throws std::runtime_error naming the folder and
    /// the holder's pid when another process holds it.
    FolderLock(const std::string& dir, const std::string& name, const std::string& what);
    ~FolderLock();
    FolderLock(const FolderLock&) = delete;
    FolderLock& operator=(const FolderLock&) = delete;

private:
    int fd_ = -1;
};

}  // namespace debrisflow

#pragma once
// An exclusive advisory lock on a file (flock), held for the object's lifetime. The bed cache
// uses it so that two workers asked for the same bed at once prepare it once: the second waits
// and then reads the first one's file. The kernel drops the lock when its holder dies, so a
// crashed worker never leaves a bed locked.
#include <filesystem>
#include <functional>

namespace furrow::scenarios {

class FileLock {
 public:
  // Blocks until the lock on `path` (created if missing) is held, polling `cancelled` (may be
  // empty) every `poll_s` seconds while another process or thread holds it; returns with
  // held() false when cancelled. Throws std::runtime_error when the file cannot be opened.
  FileLock(const std::filesystem::path& path, const std::function<bool()>& cancelled,
           double poll_s = 0.5);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  bool held() const { return held_; }

 private:
  int fd_ = -1;
  bool held_ = false;
};

}  // namespace furrow::scenarios

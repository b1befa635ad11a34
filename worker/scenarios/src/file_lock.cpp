#include "file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace furrow::scenarios {

FileLock::FileLock(const std::filesystem::path& path, const std::function<bool()>& cancelled,
                   double poll_s) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot open lock file " + path.string() + ": " +
                             std::strerror(errno));
  }
  // Each FileLock opens its own file description, so threads of one process exclude each other
  // as processes do (flock locks belong to the open file description).
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK && errno != EINTR) {
      throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(errno));
    }
    if (cancelled && cancelled()) return;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  held_ = true;
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the description releases the lock
}

}  // namespace furrow::scenarios

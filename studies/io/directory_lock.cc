#include "studies/io/directory_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "studies/io/exit_codes.h"

namespace roverhm {

namespace {

// Attempts before giving up when the lock file keeps being replaced under us (never in practice:
// each retry needs a concurrent release between our open and our flock).
constexpr int kMaxAttempts = 100;

std::string ReadHolderPid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.empty() ? "unknown" : s;
}

}  // namespace

DirectoryLock::DirectoryLock(const std::string& flag, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::invalid_argument(flag + " " + dir + ": exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw std::invalid_argument(flag + " " + dir + ": cannot create directory: " + ec.message());
  path_ = (fs::path(dir) / kFileName).string();
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw std::invalid_argument(flag + " " + dir + ": cannot create the lock file " + path_ + ": " +
                               std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string holder = ReadHolderPid(fd);
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw OutputRefusedError(flag + " " + dir + " is being written by another roverhm process (pid " +
                                 holder + ")");
      throw std::runtime_error(flag + " " + dir + ": cannot lock " + path_ + ": " + std::strerror(err));
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      fd_ = fd;
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
        // The pid is only for other processes' messages: the lock itself is held.
      }
      return;
    }
    ::close(fd);  // unlinked by a releasing holder between our open and flock: try again
  }
  throw std::runtime_error(flag + " " + dir + ": cannot lock " + path_ + ": it keeps being replaced");
}

DirectoryLock::~DirectoryLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

}  // namespace roverhm

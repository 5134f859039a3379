#include "studies/io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "studies/io/directory_lock.h"
#include "studies/io/exit_codes.h"

namespace roverhm {

namespace {

namespace fs = std::filesystem;

// Distinguishes the temporaries of concurrent writes within one process.
std::atomic<unsigned long> temporary_sequence{0};

[[noreturn]] void WriteError(const std::string& path, int err) {
  throw std::runtime_error("cannot write '" + path + "': " + std::strerror(err));
}

bool AllDigits(const std::string& s, size_t begin, size_t end) {
  if (begin >= end) return false;
  for (size_t i = begin; i < end; ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

// The pid part of a temporary's name (IsAtomicTemporaryName(name) must hold).
long TemporaryPid(const std::string& name) {
  const size_t at = name.rfind(".tmp.") + 5;
  return std::stol(name.substr(at, name.find('.', at) - at));
}

// The nearest existing ancestor of `p` (p itself if it exists); "." for a relative path none of
// whose components exist.
fs::path NearestExisting(fs::path p) {
  std::error_code ec;
  p = p.lexically_normal();
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  return p.empty() ? fs::path(".") : p;
}

void CheckWritableDirectory(const std::string& flag, const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument(flag + ": '" + dir.string() + "' is not a directory");
  // access(2) says yes to root on /proc or a read-only mount: create (and remove) a probe file.
  const fs::path probe = dir / (".roverhm-write-probe." + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0 && errno != EEXIST)
    throw std::invalid_argument(flag + ": directory '" + dir.string() + "' is not writable: " +
                             std::strerror(errno));
  if (fd >= 0) {
    ::close(fd);
    ::unlink(probe.c_str());
  }
}

// What `st` (an lstat of an existing path) is, for messages: "a character device", ...
std::string FileKind(const struct stat& st) {
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  if (S_ISDIR(st.st_mode)) return "a directory";
  return "not a regular file";
}

// A single-file output replaces only a regular file (or a symbolic link, which rename(2)
// replaces itself, never its target): never a device node (/dev/null as root), a FIFO, a
// socket or a directory. Throws OutputRefusedError naming `label` and the kind.
void CheckReplaceable(const std::string& label, const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // absent: nothing is replaced
  if (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode)) return;
  throw OutputRefusedError(label + ": '" + path + "' is " + FileKind(st) +
                           ", not a regular file: an output replaces only regular files");
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  CheckReplaceable("cannot write", path);
  std::string tmp;
  int fd = -1;
  while (fd < 0) {
    tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(temporary_sequence++);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) WriteError(path, errno);
  }
  size_t written = 0;
  int err = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    written += static_cast<size_t>(n);
  }
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0) {
    // Checked again just before the rename: the target may have been replaced meanwhile.
    try {
      CheckReplaceable("cannot write", path);
    } catch (...) {
      ::unlink(tmp.c_str());
      throw;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  }
  if (err != 0) {
    ::unlink(tmp.c_str());
    WriteError(path, err);
  }
}

bool IsAtomicTemporaryName(const std::string& name) {
  const size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0) return false;
  const size_t begin = at + 5, dot = name.find('.', begin);
  if (dot == std::string::npos) return AllDigits(name, begin, name.size());
  return AllDigits(name, begin, dot) && AllDigits(name, dot + 1, name.size());
}

int RemoveStaleTemporaries(const std::string& dir) {
  int removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!IsAtomicTemporaryName(name) || !e.is_regular_file(ec)) continue;
    long pid = 0;
    try {
      pid = TemporaryPid(name);
    } catch (const std::exception&) {
      pid = 0;  // digits beyond long: no such process
    }
    const bool alive = pid > 0 && pid <= INT32_MAX &&
                       (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
    if (!alive && fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

bool DirectoryHoldsOutputs(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name != DirectoryLock::kFileName && !IsAtomicTemporaryName(name)) return true;
  }
  return false;
}

void CheckOutputFile(const std::string& flag, const std::string& path, bool force) {
  if (path.empty()) throw std::invalid_argument(flag + ": empty path");
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec))
    throw std::invalid_argument(flag + " " + path + ": is a directory, a file path is expected");
  CheckReplaceable(flag + " " + path, path);  // with or without --force
  // rename(2) replaces an existing file whatever its mode: only the directory must be writable.
  if (fs::exists(fs::symlink_status(p, ec)) && !force)
    throw OutputRefusedError(flag + " " + path + " exists (use --force to overwrite)");
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  CheckWritableDirectory(flag + " " + path, NearestExisting(parent));
}

void CheckOutputDirectory(const std::string& flag, const std::string& dir) {
  if (dir.empty()) throw std::invalid_argument(flag + ": empty path");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::invalid_argument(flag + " " + dir + ": exists and is not a directory");
  CheckWritableDirectory(flag + " " + dir, NearestExisting(dir));
}

}  // namespace roverhm

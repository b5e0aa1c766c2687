#include "core/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "core/error.hpp"

#ifndef CRAWLBENCH_INSTALL_DATADIR
#define CRAWLBENCH_INSTALL_DATADIR ""
#endif

namespace crawlbench::core {
namespace fs = std::filesystem;

namespace {

std::string system_reason() { return std::strerror(errno); }

/// Writes all of `data` to `fd`; false (errno set) when the system refuses part of it.
bool write_all(int fd, const std::string& data) {
  size_t written = 0;
  while (written < data.size()) {
    const ssize_t n = ::write(fd, data.data() + written, data.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    written += static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

void write_file_atomically(const fs::path& file, const std::string& content) {
  const fs::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError("cannot write " + file.string() + ": " + system_reason());
  const bool written = write_all(fd, content);
  const std::string reason = written ? "" : system_reason();
  // close() reports errors of delayed writes (NFS, some full-disk cases): check it too.
  const bool closed = ::close(fd) == 0;
  if (!written || !closed) {
    const std::string why = written ? system_reason() : reason;
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw FileError("cannot write " + file.string() + ": " + why + " (the previous file, if any, " +
                    "is unchanged)");
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const std::string why = system_reason();
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw FileError("cannot rename " + tmp.string() + " to " + file.string() + ": " + why);
  }
}

FolderLock::FolderLock(const fs::path& folder, const std::string& purpose) {
  const fs::path file = folder / kFileName;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FileError("cannot create " + file.string() + ": " + system_reason());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    std::string holder;
    char buffer[512] = {};
    const ssize_t n = ::pread(fd_, buffer, sizeof buffer - 1, 0);
    if (n > 0) holder.assign(buffer, static_cast<size_t>(n));
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) {
      throw FileError("cannot lock " + file.string() + ": " + std::strerror(error));
    }
    throw InputError(folder.string() + " is in use by another crawlbench process" +
                     (holder.empty() ? std::string() : " (" + holder + ")") +
                     "; wait for it to finish, or choose another folder");
  }
  const std::string holder = purpose + ", pid " + std::to_string(::getpid()) + "\n";
  // Best effort: the lock is the flock, the text only helps the message above.
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, holder.data(), holder.size(), 0);
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

fs::path resolve_data_path(const fs::path& path, const fs::path& suite_dir) {
  if (path.is_absolute()) {
    if (fs::exists(path)) return path;
    throw FileError(path.string() + ": no such file");
  }
  std::vector<fs::path> tried;
  for (fs::path dir = fs::absolute(suite_dir);; dir = dir.parent_path()) {
    tried.push_back(dir / path);
    if (fs::exists(tried.back())) return tried.back();
    if (dir == dir.parent_path()) break;
  }
  if (std::string(CRAWLBENCH_INSTALL_DATADIR).size() > 0) {
    tried.push_back(fs::path(CRAWLBENCH_INSTALL_DATADIR) / path);
    if (fs::exists(tried.back())) return tried.back();
  }
  throw FileError(path.string() + ": not found relative to " + suite_dir.string() +
                  ", its parent folders or the installed data (" + std::to_string(tried.size()) +
                  " places)");
}

}  // namespace crawlbench::core

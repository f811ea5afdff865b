#include "common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace rheo {

bool write_file_atomically(const std::string& path, const void* data, std::size_t size, std::string* error,
                           bool durable) {
  const std::string tmp = path + ".tmp";
  auto failed = [&](const char* step, int fd) {
    const int e = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    if (error) *error = std::string(step) + ": " + std::strerror(e);
    return false;
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return failed("open", -1);
  const char* p = static_cast<const char*>(data);
  std::size_t left = size;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return failed("write", fd);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  // A file system may report a failed write only here (NFS, quota, delayed
  // allocation): both must succeed before the file replaces PATH.
  if (durable && ::fsync(fd) != 0 && errno != EINVAL) return failed("fsync", fd);
  if (::close(fd) != 0) return failed("close", -1);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return failed("rename", -1);
  return true;
}

}  // namespace rheo

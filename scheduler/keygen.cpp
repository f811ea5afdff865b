#include "scheduler/keygen.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "net/curve_keys.h"

namespace rheo {

namespace {

// Created with its final mode (no window in which a secret is world-readable).
void write_file(const std::string& path, const std::string& text, mode_t mode, bool force) {
  if (!force && std::filesystem::exists(path))
    throw std::runtime_error(path + ": exists; refusing to overwrite a key (use --force)");
  std::filesystem::remove(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, mode);
  if (fd < 0) throw std::runtime_error(path + ": " + std::strerror(errno));
  ::fchmod(fd, mode);  // umask must not widen or narrow it
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  if (!ok) throw std::runtime_error(path + ": write failed");
}

}  // namespace

KeygenPaths write_keypair(const std::string& prefix, bool force) {
  if (prefix.empty()) throw std::runtime_error("--out: a path prefix is required (writes PREFIX.key and PREFIX.pub)");
  const auto keys = curve::generate_keypair();
  KeygenPaths p{prefix + ".key", prefix + ".pub"};
  write_file(p.secret_file, "# rheosweep CURVE secret key: keep private\n" + keys.secret_z85 + "\n", 0600, force);
  write_file(p.public_file, "# rheosweep CURVE public key\n" + keys.public_z85 + "\n", 0644, force);
  return p;
}

}  // namespace rheo

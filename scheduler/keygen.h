#pragma once
// `rheosweep keygen --out PREFIX`: a CURVE key pair for the scheduler or a
// worker. PREFIX.key holds the secret key (mode 0600), PREFIX.pub the public
// key (mode 0644), each one Z85 line after a comment line saying what it is.
// The scheduler gets its own PREFIX.key (--curve-secret); each worker gets
// its PREFIX.key (--key) and the scheduler's PREFIX.pub (--server-key); the
// workers' .pub files go into the scheduler's --authorized-keys directory.

#include <string>

namespace rheo {

struct KeygenPaths {
  std::string secret_file, public_file;
};

// Writes both files; refuses (std::runtime_error, one line) to overwrite an
// existing file unless `force`.
KeygenPaths write_keypair(const std::string& prefix, bool force = false);

}  // namespace rheo

#pragma once
// CURVE key files, shared by the worker (--server-key, --key) and the
// scheduler (--curve-secret, --authorized-keys, `rheosweep keygen`).
//
// A key file holds one Z85 key (40 characters) on its first line that is not
// empty and not a '#' comment. PREFIX.key holds a secret key (mode 0600),
// PREFIX.pub the matching public key (mode 0644); the public key of a secret
// is derived (Curve25519), so a .key file is all a process needs for itself.

#include <stdexcept>
#include <string>

namespace rheo::curve {

struct KeyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct KeyPair {
  std::string public_z85;
  std::string secret_z85;
};

// Throws KeyError when libzmq lacks CURVE.
KeyPair generate_keypair();
// Public key of a Z85 secret key; throws KeyError if it is not a valid key.
std::string public_from_secret(const std::string& secret_z85);
// Reads and checks the key in `path`; throws KeyError "PATH: reason".
std::string read_key_file(const std::string& path);
// True for 40 Z85 characters that decode to 32 bytes.
bool is_z85_key(const std::string& s);
// Z85 text of a 32-byte binary key (as a ZAP request carries it).
std::string z85_of_binary(const unsigned char* key32);

}  // namespace rheo::curve

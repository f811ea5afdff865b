#include "net/curve_keys.h"

#include <fstream>

#include <zmq.h>

namespace rheo::curve {

KeyPair generate_keypair() {
  if (!zmq_has("curve")) throw KeyError("this libzmq is built without CURVE");
  char pub[41], sec[41];
  if (zmq_curve_keypair(pub, sec) != 0) throw KeyError("zmq_curve_keypair failed");
  return {pub, sec};
}

bool is_z85_key(const std::string& s) {
  if (s.size() != 40) return false;
  unsigned char bin[32];
  return zmq_z85_decode(bin, s.c_str()) != nullptr;
}

std::string public_from_secret(const std::string& secret_z85) {
  if (!is_z85_key(secret_z85)) throw KeyError("not a Z85 CURVE key (40 characters expected)");
  char pub[41];
  if (zmq_curve_public(pub, secret_z85.c_str()) != 0) throw KeyError("zmq_curve_public failed");
  return pub;
}

std::string read_key_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw KeyError(path + ": cannot open key file");
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    const auto e = line.find_last_not_of(" \t\r");
    const std::string key = line.substr(b, e - b + 1);
    if (!is_z85_key(key)) throw KeyError(path + ": not a Z85 CURVE key (40 characters expected)");
    return key;
  }
  throw KeyError(path + ": no key in file");
}

std::string z85_of_binary(const unsigned char* key32) {
  char out[41];
  zmq_z85_encode(out, key32, 32);
  return out;
}

}  // namespace rheo::curve

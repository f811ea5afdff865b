#include "scheduler/job_identity.h"

#include <sodium.h>

#include <stdexcept>

#include "common/job_json.h"

namespace rheo {

using nlohmann::json;

const json& introduction_defaults() {
  // Frozen on introduction (schema v1 of the job, 2026-12). Do not edit a
  // value here when a default in job_spec.h changes: that would change the id
  // of every job that relied on the old default. Add new keys only.
  static const json defaults = json::parse(R"({
    "n": 10000,
    "seed": 1,
    "model": {"mu": 1.0, "kn": 1.0, "kt": 0.5, "gamma_n": 0.1, "zeta": 0.1},
    "numerics": {"dt": 0.05, "skin": 0.2, "sort_interval": 100, "max_overlap": 0.5,
                 "fire_ftol": 1e-9, "fire_steps_max": 200000, "retry_halve_dt": false},
    "run": {"strain_max": 50.0, "steps_max": 0, "strain_transient_min": 1.0, "rel_error": 0.02,
            "sample_strain": 0.01, "analysis_strain": 0.2, "particle_steps_max": 0},
    "init": {"from_file": ""},
    "observables": ["flow", "contacts", "dissipation", "velocities"]
  })");
  return defaults;
}

namespace {

// Equal as job values: numbers compare by value (10000 and 10000.0 are one
// default), everything else structurally.
bool same_value(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>();
  return a == b;
}

}  // namespace

json strip_defaults(const json& full, const json& defaults) {
  json out = json::object();
  for (auto it = full.begin(); it != full.end(); ++it) {
    auto d = defaults.find(it.key());
    if (d == defaults.end()) {
      out[it.key()] = it.value();
    } else if (it.value().is_object() && d->is_object()) {
      json sub = strip_defaults(it.value(), *d);
      if (!sub.empty()) out[it.key()] = std::move(sub);
    } else if (!same_value(it.value(), *d)) {
      out[it.key()] = it.value();
    }
  }
  return out;
}

json strip_introduction_defaults(const json& full) { return strip_defaults(full, introduction_defaults()); }

std::string sha256_hex(const std::string& text) {
  if (sodium_init() < 0) throw std::runtime_error("libsodium: initialisation failed");
  unsigned char h[crypto_hash_sha256_BYTES];
  crypto_hash_sha256(h, reinterpret_cast<const unsigned char*>(text.data()), text.size());
  static const char* hex = "0123456789abcdef";
  std::string s;
  s.reserve(2 * sizeof h);
  for (unsigned char c : h) {
    s += hex[c >> 4];
    s += hex[c & 15];
  }
  return s;
}

JobIdentity job_identity(const json& spec) {
  JobIdentity out;
  out.full = job_to_json(job_from_json(spec));
  out.canonical = strip_introduction_defaults(out.full).dump();
  out.id = sha256_hex(out.canonical);
  return out;
}

}  // namespace rheo

#pragma once
// Job identity: the SHA-256 (libsodium crypto_hash_sha256), as 64 lower-case
// hex digits, of the job's canonical form (docs/store.md):
//   1. validate and fill in every default: job_to_json(job_from_json(spec));
//   2. remove every key whose value equals its default-of-introduction (the
//      default it had when the key was added, frozen in job_identity.cpp),
//      and any object left empty; phi and rate have no default and stay;
//   3. dump with nlohmann::json (sorted keys, no whitespace, shortest
//      round-trip numbers).
// So the same job spelled differently (defaults explicit or omitted, keys in
// another order) has one id, and adding a parameter with a default later does
// not change the id of any existing job.

#include <string>

#include <nlohmann/json.hpp>

namespace rheo {

struct JobIdentity {
  std::string id;         // 64 hex digits
  nlohmann::json full;    // every default filled in: what the worker runs
  std::string canonical;  // the hashed text (step 3)
};

// Throws JobError (common/job_json.h) when the spec does not validate.
JobIdentity job_identity(const nlohmann::json& spec);

// The frozen defaults-of-introduction, as a job JSON without phi and rate.
// A key added to the job later must be added here with its default of that
// day, and keep it even if the default changes afterwards.
const nlohmann::json& introduction_defaults();

// Step 2 alone (exposed for tests and docs), against the frozen table or
// against any table of defaults (a test plays "a key added later" with it).
nlohmann::json strip_introduction_defaults(const nlohmann::json& full);
nlohmann::json strip_defaults(const nlohmann::json& full, const nlohmann::json& defaults);

// Hex SHA-256 of any text.
std::string sha256_hex(const std::string& text);

}  // namespace rheo

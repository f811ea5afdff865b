#pragma once
// The spec editing of `extend` (docs/store.md, "Extend keeps the
// identity"): a finished job measured longer keeps its id; only its
// run.rel_error (tighter) and run.strain_max (higher) change. No store, no
// SQL: Store::extend applies it to each done job.

#include <optional>

#include <nlohmann/json.hpp>

namespace rheo {

// Throws JobError naming the field unless rel_error is in (0, 1] and
// strain_max, when given, is > 0.
void check_extend_target(double rel_error, std::optional<double> strain_max);

// `spec` (a canonical full job) with run.rel_error lowered to rel_error
// and run.strain_max raised to strain_max where that tightens or lengthens
// it, canonical again; none when it asks for nothing new.
std::optional<nlohmann::json> extended_spec(const nlohmann::json& spec, double rel_error,
                                            std::optional<double> strain_max);

}  // namespace rheo

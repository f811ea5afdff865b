#include "scheduler/extend_spec.h"

#include <cmath>
#include <sstream>
#include <string>

#include "common/job_json.h"

namespace rheo {

namespace {

std::string num(double x) {
  std::ostringstream os;
  os.precision(12);
  os << x;
  return os.str();
}

}  // namespace

void check_extend_target(double rel_error, std::optional<double> strain_max) {
  if (!(std::isfinite(rel_error) && rel_error > 0.0 && rel_error <= 1.0))
    throw JobError("extend.rel_error: must be in (0, 1] (got " + num(rel_error) + ")");
  if (strain_max && !(std::isfinite(*strain_max) && *strain_max > 0.0))
    throw JobError("extend.strain_max: must be > 0 (got " + num(*strain_max) + ")");
}

std::optional<nlohmann::json> extended_spec(const nlohmann::json& spec, double rel_error,
                                            std::optional<double> strain_max) {
  nlohmann::json out = spec;
  nlohmann::json& run = out["run"];
  const bool tighter = rel_error < run.at("rel_error").get<double>();
  const bool longer = strain_max && *strain_max > run.at("strain_max").get<double>();
  if (!tighter && !longer) return std::nullopt;
  if (tighter) run["rel_error"] = rel_error;
  if (longer) run["strain_max"] = *strain_max;
  return job_to_json(job_from_json(out));  // still a valid job, canonical
}

}  // namespace rheo

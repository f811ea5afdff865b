#include "scheduler/lease_policy.h"

#include <cstdio>


namespace rheo {

bool wants_retry(const nlohmann::json& spec) {
  const auto n = spec.find("numerics");
  if (n == spec.end() || !n->is_object()) return false;
  const auto r = n->find("retry_halve_dt");
  return r != n->end() && r->is_boolean() && r->get<bool>();
}

bool should_retry_halved_dt(const nlohmann::json& result, bool already_retried) {
  if (already_retried) return false;
  if (result.value("status", "") != "unstable") return false;
  const auto job = result.find("job");
  return job != result.end() && wants_retry(*job);
}

std::string retry_event_text(std::int64_t unstable_attempt, const std::string& reason,
                             std::optional<double> checkpoint_strain) {
  std::string from = "the preparation";
  if (checkpoint_strain) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", *checkpoint_strain);  // as the store logs strains
    from = std::string("the checkpoint at strain ") + buf;
  }
  return "unstable at attempt " + std::to_string(unstable_attempt) + " (" + reason +
         "); retried once with dt halved from " + from;
}

nlohmann::json halved_dt_spec(const nlohmann::json& spec) {
  nlohmann::json s = spec;
  s["numerics"]["dt"] = s["numerics"]["dt"].get<double>() / 2.0;
  return s;
}

}  // namespace rheo

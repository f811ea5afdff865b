#include "scheduler/lease_policy.h"

#include "scheduler/store.h"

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

std::optional<std::string> retry_record(const Store& store, const std::string& job_id) {
  std::int64_t after = 0;
  for (;;) {
    const auto page = store.events(after, 1000);
    if (page.empty()) return std::nullopt;
    for (const auto& e : page) {
      if (e.job_id == job_id && e.kind == kRetryEvent) return e.text;
      after = e.seq;
    }
  }
}

nlohmann::json halved_dt_spec(const nlohmann::json& spec) {
  nlohmann::json s = spec;
  s["numerics"]["dt"] = s["numerics"]["dt"].get<double>() / 2.0;
  return s;
}

}  // namespace rheo

#include "common/result_json.h"

#include <cmath>
#include <stdexcept>

#include "common/job_json.h"

namespace rheo {

using nlohmann::json;

namespace {

double finite(double x, const std::string& what) {
  if (!std::isfinite(x)) throw std::invalid_argument("result." + what + ": not finite");
  return x;
}

json vec(const std::vector<double>& v, const std::string& what) {
  json a = json::array();
  for (double x : v) a.push_back(finite(x, what));
  return a;
}

}  // namespace

json result_to_json(const Result& r) {
  json j;
  j["status"] = to_string(r.status);
  if (!r.reason.empty()) j["reason"] = r.reason;
  j["strain"] = finite(r.strain, "strain");
  j["steady_state_strain"] = finite(r.steady_state_strain, "steady_state_strain");
  j["steps"] = r.steps;
  j["wall_s"] = finite(r.wall_s, "wall_s");
  j["particle_steps_per_s"] = finite(r.particle_steps_per_s, "particle_steps_per_s");
  j["target_met"] = r.target_met;
  if (r.stderr_confidence > 0.0) j["stderr_confidence"] = finite(r.stderr_confidence, "stderr_confidence");
  json obs = json::object();
  for (const auto& [name, e] : r.observables)
    obs[name] = {{"mean", finite(e.mean, name + ".mean")},
                 {"stderr", finite(e.stderr_, name + ".stderr")},
                 {"n_eff", finite(e.n_eff, name + ".n_eff")}};
  j["observables"] = obs;
  if (!r.functions.empty()) {
    json fn = json::object();
    for (const auto& [name, f] : r.functions)
      fn[name] = {{"x", vec(f.x, name + ".x")}, {"value", vec(f.value, name + ".value")},
                  {"err", vec(f.err, name + ".err")}};
    j["functions"] = fn;
  }
  if (!r.notes.empty()) j["notes"] = r.notes;
  j["job"] = job_to_json(r.job);
  j["provenance"] = {{"version", r.provenance.version},     {"git_commit", r.provenance.git_commit},
                     {"compiler", r.provenance.compiler},   {"flags", r.provenance.flags},
                     {"build_type", r.provenance.build_type}, {"host", r.provenance.host}};
  if (!r.provenance.simd.empty()) j["provenance"]["simd"] = r.provenance.simd;
  if (r.provenance.threads > 0) j["provenance"]["threads"] = r.provenance.threads;
  return j;
}

Result result_from_json(const json& j) {
  if (!j.is_object()) throw std::invalid_argument("result: must be an object");
  Result r;
  try {
    r.status = status_from_string(j.at("status").get<std::string>());
    r.reason = j.value("reason", std::string());
    r.strain = j.at("strain").get<double>();
    r.steady_state_strain = j.at("steady_state_strain").get<double>();
    r.steps = j.at("steps").get<std::int64_t>();
    r.wall_s = j.at("wall_s").get<double>();
    r.particle_steps_per_s = j.at("particle_steps_per_s").get<double>();
    r.target_met = j.value("target_met", false);
    r.stderr_confidence = j.value("stderr_confidence", 0.0);
    for (const auto& [name, e] : j.at("observables").items())
      r.observables[name] = {e.at("mean").get<double>(), e.at("stderr").get<double>(), e.at("n_eff").get<double>()};
    if (j.contains("functions"))
      for (const auto& [name, f] : j.at("functions").items())
        r.functions[name] = {f.at("x").get<std::vector<double>>(), f.at("value").get<std::vector<double>>(),
                             f.at("err").get<std::vector<double>>()};
    if (j.contains("notes")) r.notes = j.at("notes").get<std::map<std::string, std::string>>();
    r.job = job_from_json(j.at("job"));
    const json& p = j.at("provenance");
    r.provenance.version = p.value("version", "");
    r.provenance.git_commit = p.value("git_commit", "");
    r.provenance.compiler = p.value("compiler", "");
    r.provenance.flags = p.value("flags", "");
    r.provenance.build_type = p.value("build_type", "");
    r.provenance.host = p.value("host", "");
    r.provenance.simd = p.value("simd", "");
    r.provenance.threads = p.value("threads", 0);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("result: malformed: ") + e.what());
  }
  if (const std::string why = status_problem(r.status, r.target_met, r.job.run.stopping); !why.empty())
    throw std::invalid_argument(why);
  return r;
}

}  // namespace rheo

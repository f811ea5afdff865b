#include "scheduler/lease_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include "common/job_json.h"
#include "common/result.h"
#include "common/runner_checkpoint.h"

namespace rheo {

using nlohmann::json;

namespace {

// The first dotted path where two canonical jobs differ.
std::string first_difference(const json& a, const json& b, const std::string& path) {
  const auto name = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const auto jt = b.find(it.key());
      if (jt == b.end()) return name(it.key());
      if (auto d = first_difference(*it, *jt, name(it.key())); !d.empty()) return d;
    }
    for (auto jt = b.begin(); jt != b.end(); ++jt)
      if (!a.contains(jt.key())) return name(jt.key());
    return "";
  }
  return a == b ? "" : (path.empty() ? std::string("(whole job)") : path);
}

}  // namespace

std::string checkpoint_problem(const JobSpec& leased, const Blob& blob) {
  try {
    (void)decode_checkpoint(leased, blob);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

std::string result_problem(const json& result, const json& leased_spec, bool warm_started) {
  const auto echo = result.find("job");
  if (echo == result.end()) return "result.job: required (the job as run)";
  JobSpec leased;
  json mine, theirs;
  try {
    leased = job_from_json(leased_spec);
    mine = job_to_json(leased);
  } catch (const std::exception& e) {
    return std::string("leased spec unreadable: ") + e.what();
  }
  try {
    theirs = job_to_json(job_from_json(*echo));
  } catch (const std::exception& e) {
    return std::string("result.job: ") + e.what();
  }
  if (mine != theirs)
    return "result.job: differs from the leased spec at " + first_difference(mine, theirs, "");
  try {
    const Status status = status_from_string(result.value("status", ""));
    if (std::string why = status_problem(status, result.value("target_met", false), leased.run.stopping);
        !why.empty())
      return why;
  } catch (const std::invalid_argument& e) {
    return std::string("result.") + e.what();
  }
  // A job started from a configuration (a warm start, or the user's
  // init.from_file) reports the simulation's strain, which begins at the
  // configuration's; the scheduler does not read configurations, so only a
  // job prepared from scratch has its strain bounded here.
  const auto init = mine.find("init");
  const bool from_file = init != mine.end() && init->is_object() && !init->value("from_file", std::string()).empty();
  if (from_file || warm_started) return "";
  const double strain = result.value("strain", 0.0);
  const double budget = mine["run"]["strain_max"].get<double>();
  const double rate = mine["rate"].get<double>();
  const double step = (rate > 0.0 ? rate : 1.0) * mine["numerics"]["dt"].get<double>();
  if (!(strain <= budget + step + 1e-9 * budget)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "result.strain: %.12g exceeds the budget run.strain_max %.12g", strain, budget);
    return buf;
  }
  return "";
}

std::string final_state_problem(const std::string& xyz, const json& leased_spec) {
  // The first line of an extended XYZ file is the particle count; the rest is
  // the worker's to read when it starts a job from it.
  const std::string first = xyz.substr(0, xyz.find('\n'));
  std::int64_t n = -1;
  if (!first.empty() && first.size() <= 12 && first.find_first_not_of("0123456789") == std::string::npos)
    n = std::stoll(first);
  const std::int64_t want = leased_spec.value("n", std::int64_t{-1});
  if (n != want)
    return "result.final_state: first line must be the particle count " + std::to_string(want) + " (got \"" +
           first.substr(0, 40) + "\")";
  return "";
}

}  // namespace rheo

// Warm-start policy (scheduler/warm_start.h): which finished job a job of a
// warm-start sweep starts from, and when it waits for one.
#include <catch2/catch.hpp>

#include <algorithm>

#include "common/job_json.h"
#include "scheduler/warm_start.h"

using rheo::JobSpec;
using rheo::Status;
using rheo::warm_start::StoredJob;

namespace {

JobSpec job_at(double phi, double rate) {
  JobSpec j;
  j.phi = phi;
  j.rate = rate;
  j.n = 100;
  return j;
}

StoredJob done(const std::string& id, double phi, double rate, Status st = Status::converged) {
  StoredJob s;
  s.job_id = id;
  s.job = job_at(phi, rate);
  s.finished = true;
  s.status = st;
  s.has_final_state = true;
  return s;
}

StoredJob pending(const std::string& id, double phi, double rate) {
  StoredJob s;
  s.job_id = id;
  s.job = job_at(phi, rate);
  return s;
}

}  // namespace

TEST_CASE("the source is the finished job of the same phi at the nearest higher rate") {
  const std::vector<StoredJob> jobs = {done("a", 0.80, 1e-2), done("b", 0.80, 1e-3),
                                       done("c", 0.79, 1e-4), done("d", 0.80, 1e-5)};
  auto src = rheo::warm_start::pick_source(job_at(0.80, 1e-4), jobs);
  REQUIRE(src);
  CHECK(jobs[*src].job_id == "b");  // 1e-3 is the lowest rate above 1e-4 at phi 0.80
}

TEST_CASE("no source above the highest rate of a chain: cold start") {
  const std::vector<StoredJob> jobs = {done("a", 0.80, 1e-3), done("b", 0.80, 1e-4)};
  CHECK_FALSE(rheo::warm_start::pick_source(job_at(0.80, 1e-2), jobs));
  CHECK_FALSE(rheo::warm_start::pick_source(job_at(0.80, 1e-3), jobs));  // equal rate is not above
}

TEST_CASE("a different seed, N or contact law is another chain") {
  StoredJob other_seed = done("a", 0.80, 1e-2);
  other_seed.job.seed = 7;
  StoredJob other_n = done("b", 0.80, 1e-2);
  other_n.job.n = 200;
  StoredJob other_mu = done("c", 0.80, 1e-2);
  other_mu.job.model.mu = 0.0;
  const std::vector<StoredJob> jobs = {other_seed, other_n, other_mu};
  CHECK_FALSE(rheo::warm_start::pick_source(job_at(0.80, 1e-3), jobs));
}

TEST_CASE("run budgets and numerics do not split a chain") {
  StoredJob s = done("a", 0.80, 1e-2);
  s.job.run.rel_error = 0.05;
  s.job.numerics.dt = 0.02;
  s.job.observables = {"flow"};
  const std::vector<StoredJob> jobs = {s};
  CHECK(rheo::warm_start::pick_source(job_at(0.80, 1e-3), jobs));
}

TEST_CASE("failed jobs and jobs without a stored final state are skipped") {
  StoredJob no_state = done("b", 0.80, 2e-3);
  no_state.has_final_state = false;
  const std::vector<StoredJob> jobs = {done("a", 0.80, 1e-2), no_state,
                                       done("c", 0.80, 1.5e-3, Status::unstable),
                                       done("d", 0.80, 1.2e-3, Status::invalid)};
  auto src = rheo::warm_start::pick_source(job_at(0.80, 1e-3), jobs);
  REQUIRE(src);
  CHECK(jobs[*src].job_id == "a");
  StoredJob budget = done("e", 0.80, 3e-3, Status::budget_exhausted);
  auto with_budget = jobs;
  with_budget.push_back(budget);
  src = rheo::warm_start::pick_source(job_at(0.80, 1e-3), with_budget);
  REQUIRE(src);
  CHECK(with_budget[*src].job_id == "e");  // a steady state that missed its error target is still a steady state
}

TEST_CASE("equal rates: the smallest job id wins, whatever the row order") {
  const std::vector<StoredJob> fwd = {done("x", 0.80, 1e-2), done("m", 0.80, 1e-2)};
  const std::vector<StoredJob> rev = {done("m", 0.80, 1e-2), done("x", 0.80, 1e-2)};
  CHECK(fwd[*rheo::warm_start::pick_source(job_at(0.80, 1e-3), fwd)].job_id == "m");
  CHECK(rev[*rheo::warm_start::pick_source(job_at(0.80, 1e-3), rev)].job_id == "m");
}

TEST_CASE("a chain runs from high to low rate: a job waits while a higher-rate job of its chain is unfinished") {
  const std::vector<StoredJob> jobs = {pending("a", 0.80, 1e-2), done("b", 0.79, 1e-2),
                                       pending("c", 0.80, 1e-4)};
  CHECK(rheo::warm_start::waits_for_source(job_at(0.80, 1e-3), jobs));   // waits for a
  CHECK_FALSE(rheo::warm_start::waits_for_source(job_at(0.80, 1e-2), jobs));  // top of its chain
  CHECK_FALSE(rheo::warm_start::waits_for_source(job_at(0.79, 1e-3), jobs));  // its source b is done
  const std::vector<StoredJob> failed = {done("a", 0.80, 1e-2, Status::unstable)};
  CHECK_FALSE(rheo::warm_start::waits_for_source(job_at(0.80, 1e-3), failed));
}

namespace {

// The numeric leaves of a JSON object, as dotted paths.
void numeric_leaves(const nlohmann::json& j, const std::string& path, std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = path.empty() ? it.key() : path + "." + it.key();
    if (it->is_object())
      numeric_leaves(*it, p, out);
    else if (it->is_number())
      out.push_back(p);
  }
}

nlohmann::json::json_pointer pointer(const std::string& dotted) {
  std::string p = "/" + dotted;
  for (char& c : p)
    if (c == '.') c = '/';
  return nlohmann::json::json_pointer(p);
}

}  // namespace

TEST_CASE("chain_fields are exactly the fields besides phi that same_chain compares") {
  // The store's queue read matches chains on chain_fields() in SQL
  // (scheduler/store_lease.cpp); same_chain is the C++ rule. Changing one
  // listed field must leave the chain, changing any other numeric field but
  // phi must not.
  const JobSpec base = job_at(0.80, 1e-3);
  const nlohmann::json j = rheo::job_to_json(base);
  const auto& fields = rheo::warm_start::chain_fields();
  for (const std::string& f : fields) {
    INFO(f);
    REQUIRE(j.contains(pointer(f)));
    nlohmann::json other = j;
    const nlohmann::json v = other[pointer(f)];
    other[pointer(f)] = v.is_number_integer() ? nlohmann::json(v.get<std::int64_t>() + 2)
                                              : nlohmann::json(v.get<double>() * 2.0 + 0.25);
    CHECK_FALSE(rheo::warm_start::same_chain(base, rheo::job_from_json(other)));
  }
  std::vector<std::string> leaves;
  numeric_leaves(j, "", leaves);
  int others = 0;
  for (const std::string& f : leaves) {
    if (f == "phi" || std::find(fields.begin(), fields.end(), f) != fields.end()) continue;
    nlohmann::json other = j;
    const nlohmann::json v = other[pointer(f)];
    other[pointer(f)] = v.is_number_integer() ? nlohmann::json(v.get<std::int64_t>() + 1)
                                              : nlohmann::json(v.get<double>() * 0.5);
    JobSpec changed;
    try {
      changed = rheo::job_from_json(other);
    } catch (const rheo::JobError&) {
      continue;  // not a valid job with that value: nothing to compare
    }
    INFO(f);
    CHECK(rheo::warm_start::same_chain(base, changed));
    ++others;
  }
  CHECK(others >= 5);  // rate, budgets, targets, dt, ...: the loop compared real fields
}

#include "worker/run/analyze_command.h"

#include <algorithm>
#include <exception>

#include "common/result_json.h"
#include "worker/io/xyz.h"
#include "worker/run/microstructure.h"

namespace rheo {

namespace {
const std::vector<std::string> kGroups = {"correlations", "connectivity", "loops", "snapshot"};
}

int analyze_command(const AnalyzeOptions& o, std::ostream& out, std::ostream& err) {
  JobSpec job;
  job.observables.clear();
  for (const auto& g : o.observables) {
    if (std::find(kGroups.begin(), kGroups.end(), g) == kGroups.end()) {
      err << "--observables: unknown group '" << g
          << "' (allowed: correlations, connectivity, loops, snapshot)\n";
      return 2;
    }
    job.observables.push_back(g);
  }
  if (job.observables.empty()) {
    err << "--observables: empty (allowed: correlations, connectivity, loops, snapshot)\n";
    return 2;
  }
  Configuration c;
  try {
    c = io::read_xyz_file(o.path);
  } catch (const std::exception& e) {
    err << e.what() << "\n";
    return 2;
  }
  MicrostructureAccumulator acc(job);
  Result r;
  try {
    acc.sample(c);
    acc.finish(r);
  } catch (const std::exception& e) {
    err << o.path << ": " << e.what() << "\n";
    return 2;
  }
  if (job.wants("snapshot")) {
    std::string prefix = o.snapshot_prefix;
    if (prefix.empty()) {
      const auto dot = o.path.find_last_of('.');
      const auto slash = o.path.find_last_of('/');
      prefix = (dot != std::string::npos && (slash == std::string::npos || dot > slash) ? o.path.substr(0, dot)
                                                                                         : o.path) +
               ".snapshot";
    }
    try {
      write_snapshot(c, prefix);
    } catch (const std::exception& e) {
      err << e.what() << "\n";
      return 3;
    }
    r.notes["snapshot"] = prefix + ".{xyz,contacts.dat,png,svg}";
  }
  // The same layout as a job's result: reuse its writer, keep three parts.
  r.status = Status::converged;
  const nlohmann::json full = result_to_json(r);
  nlohmann::json j;
  for (const char* key : {"observables", "functions", "notes"})
    j[key] = full.contains(key) ? full[key] : nlohmann::json::object();
  out << j.dump(2) << "\n";
  return out ? 0 : 3;
}

}  // namespace rheo

// The report from result JSON files instead of a store: the committed data
// of a reproduction (docs/report.md, "From result files").
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/result_json.h"
#include "scheduler/job_identity.h"
#include "scheduler/report.h"

namespace rheo::report {

namespace fs = std::filesystem;

Point point_of_job(const JobSpec& job) {
  Point p;
  p.phi = job.phi;
  p.rate = job.rate;
  p.n = job.n;
  p.seed = job.seed;
  p.mu = job.model.mu;
  p.k_n = job.model.kn;
  p.from_file = job.init.from_file;
  p.k_t = job.model.kt;
  p.zeta = job.model.zeta;
  p.gamma_n = job.model.gamma_n;
  p.dt = job.numerics.dt;
  return p;
}

Point point_from_result_json(const std::string& text, const std::string& job_id) {
  const nlohmann::json j = nlohmann::json::parse(text);
  if (!j.is_object() || !j.contains("observables") || !j.contains("job"))
    throw std::runtime_error("not a result JSON (no \"observables\" and \"job\")");
  Result r = result_from_json(j);
  Point p = point_of_job(r.job);
  p.job_id = job_id.empty() ? job_identity(j.at("job")).id : job_id;
  p.status = to_string(r.status);
  p.observables = std::move(r.observables);
  p.functions = std::move(r.functions);
  p.notes = std::move(r.notes);
  p.result_json = text;
  return p;
}

namespace {

std::string read_all(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("--from-results: cannot read " + path.string());
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The texts of the results one file holds: one object, an array of
// objects, or one object per line (JSON lines).
std::vector<std::string> result_texts(const fs::path& path) {
  const std::string text = read_all(path);
  std::vector<std::string> out;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.is_array())
      for (const auto& e : j) out.push_back(e.dump());
    else
      out.push_back(text);
    return out;
  } catch (const nlohmann::json::parse_error&) {
  }
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const nlohmann::json parsed = nlohmann::json::parse(line);
      (void)parsed;
    } catch (const nlohmann::json::parse_error& e) {
      throw std::runtime_error("--from-results: " + path.string() + ":" + std::to_string(number) +
                               ": not JSON (" + e.what() + ")");
    }
    out.push_back(line);
  }
  return out;
}

std::string snapshot_beside(const fs::path& file, const std::string& job_id) {
  // FILE.json -> FILE.snapshot.png (rheosweep-worker run --out FILE.json).
  fs::path own = file;
  own.replace_extension(".snapshot.png");
  if (fs::exists(own)) return own.string();
  const fs::path by_id = file.parent_path() / (job_id + ".snapshot.png");
  return fs::exists(by_id) ? by_id.string() : std::string();
}

}  // namespace

Dataset load_result_files(const std::vector<std::string>& paths) {
  std::vector<fs::path> files;
  for (const auto& p : paths) {
    if (fs::is_directory(p)) {
      std::vector<fs::path> in_dir;
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file() && e.path().extension() == ".json") in_dir.push_back(e.path());
      if (in_dir.empty()) throw std::runtime_error("--from-results: no *.json files in " + p);
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (fs::exists(p)) {
      files.emplace_back(p);
    } else {
      throw std::runtime_error("--from-results: no such file or directory " + p);
    }
  }
  Dataset data;
  data.source = paths.size() == 1 ? paths.front() : std::to_string(files.size()) + " result files";
  std::set<std::string> seen;  // a job given twice (a folder and a file in it) counts once
  for (const auto& file : files) {
    const auto texts = result_texts(file);
    for (std::size_t i = 0; i < texts.size(); ++i) {
      Point p;
      try {
        // A file the report wrote is data/JOB_ID.json: that name is the
        // store's id. A job warm-started by an older scheduler echoes a spec
        // naming its start file, so the id computed from the echo would
        // differ from the stored one.
        const std::string stem = file.stem().string();
        const bool named_by_id = texts.size() == 1 && stem.size() == 64 &&
                                 stem.find_first_not_of("0123456789abcdef") == std::string::npos;
        p = point_from_result_json(texts[i], named_by_id ? stem : std::string());
      } catch (const std::exception& e) {
        throw std::runtime_error("--from-results: " + file.string() +
                                 (texts.size() > 1 ? " (result " + std::to_string(i + 1) + ")" : "") + ": " +
                                 e.what());
      }
      if (!seen.insert(p.job_id).second) continue;
      ++data.counts[p.status];
      // Only the statuses that carry observables are points (docs/result.md).
      if (!finished_run(status_from_string(p.status))) continue;
      p.snapshot_png = snapshot_beside(file, p.job_id);
      data.points.push_back(std::move(p));
    }
  }
  std::stable_sort(data.points.begin(), data.points.end(), [](const Point& a, const Point& b) {
    return a.phi != b.phi ? a.phi < b.phi : a.rate < b.rate;
  });
  return data;
}

}  // namespace rheo::report

// The report's one contact with the store: finished results of a sweep and
// the count of its jobs by state, read through the Store API (store.h),
// never by SQL of its own.
#include <algorithm>
#include <filesystem>

#include "scheduler/report.h"
#include "scheduler/store.h"
#include "scheduler/store_commands.h"

namespace rheo::report {

Dataset load_store(const Store& store, const std::string& sweep, const std::string& snapshot_dir) {
  require_sweep(store, sweep);  // the one wording (store_commands.h)
  ResultFilter filter;
  filter.sweep = sweep;
  Dataset data;
  data.source = store.path();
  for (const auto& row : store.results(filter)) {
    // Done jobs count by their result's status (converged, planned_length, budget_exhausted);
    // the others by their state (queued, running, failed, cancelled).
    const std::string state = row.state == JobState::done && row.has_result ? row.status : to_string(row.state);
    ++data.counts[state];
    if (row.state != JobState::done) continue;
    auto text = store.result_json(row.job_id);
    if (!text) {
      ++data.unreadable;
      continue;
    }
    try {
      Point p = point_from_result_json(*text, row.job_id);
      p.phi = row.phi;
      p.rate = row.rate;
      if (!snapshot_dir.empty()) {
        const auto png = std::filesystem::path(snapshot_dir) / (row.job_id + ".snapshot.png");
        if (std::filesystem::exists(png)) p.snapshot_png = png.string();
      }
      data.points.push_back(std::move(p));
    } catch (const std::exception&) {
      ++data.unreadable;  // counted and named in the index; one bad row must not stop a report
    }
  }
  std::stable_sort(data.points.begin(), data.points.end(), [](const Point& a, const Point& b) {
    return a.phi != b.phi ? a.phi < b.phi : a.rate < b.rate;
  });
  return data;
}

}  // namespace rheo::report

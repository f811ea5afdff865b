// The report's one contact with the store: finished results of a sweep, read
// through the Store API (store.h), never by SQL of its own.
#include "scheduler/report.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "common/result_json.h"
#include "scheduler/store.h"
#include "scheduler/store_commands.h"

namespace rheo::report {

std::vector<Point> load_points(const Store& store, const std::string& sweep, std::size_t* unreadable) {
  require_sweep(store, sweep);  // the one wording (store_commands.h)
  ResultFilter filter;
  filter.sweep = sweep;
  filter.state = JobState::done;
  std::vector<Point> points;
  std::size_t bad = 0;
  for (const auto& row : store.results(filter)) {
    auto text = store.result_json(row.job_id);
    if (!text) {
      ++bad;
      continue;
    }
    try {
      Result r = result_from_json(nlohmann::json::parse(*text));
      points.push_back(
          {row.job_id, row.phi, row.rate, std::move(r.observables), std::move(r.functions), std::move(r.notes)});
    } catch (const std::exception&) {
      ++bad;  // counted and named in the index; one bad row must not stop a report
    }
  }
  std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) {
    return a.phi != b.phi ? a.phi < b.phi : a.rate < b.rate;
  });
  if (unreadable) *unreadable = bad;
  return points;
}

}  // namespace rheo::report

#include "scheduler/run_progress.h"

#include <cstdio>
#include <sstream>

#include "scheduler/results_format.h"

namespace rheo {

namespace {
constexpr std::size_t kMaxJobLines = 20;

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}
}  // namespace

std::string ProgressView::summary(const StatusReport& rep) {
  std::int64_t total = 0;
  for (const auto& [s, n] : rep.counts) total += n;
  const auto at = [&](JobState s) { return rep.counts.count(s) ? rep.counts.at(s) : 0; };
  std::ostringstream os;
  os << "done " << at(JobState::done) + at(JobState::failed) + at(JobState::cancelled) << "/" << total;
  if (at(JobState::failed)) os << " (" << at(JobState::failed) << " failed)";
  os << ", running " << at(JobState::running) << ", queued " << at(JobState::queued);
  if (rep.jobs_per_hour > 0) os << ", " << fmt("%.3g", rep.jobs_per_hour) << " jobs/h";
  if (rep.eta_s) os << ", ETA " << fmt("%.0f", *rep.eta_s) << " s";
  return os.str();
}

std::string ProgressView::job_line(const JobRow& r) {
  std::ostringstream os;
  os << "  phi " << fmt("%.4f", r.phi) << " rate " << fmt("%.3g", r.rate) << "  strain "
     << fmt("%.3g", r.progress.strain) << "/" << fmt("%.3g", r.progress.strain_target) << "  "
     << (r.progress.phase.empty() ? "starting" : r.progress.phase);
  if (r.progress.rel_error >= 0) os << "  err " << fmt("%.2f", 100 * r.progress.rel_error) << "%";
  return os.str();
}

void ProgressView::show(const StatusReport& rep) {
  if (tty_) {
    std::ostringstream block;
    int lines = 0;
    block << summary(rep) << "\x1b[K\n";
    ++lines;
    for (std::size_t k = 0; k < rep.running.size() && k < kMaxJobLines; ++k, ++lines)
      block << job_line(rep.running[k]) << "\x1b[K\n";
    // Move up over the previous block, draw, and clear what it left below.
    if (drawn_lines_ > 0) out_ << "\x1b[" << drawn_lines_ << "F";
    out_ << block.str();
    for (int k = lines; k < drawn_lines_; ++k) out_ << "\x1b[K\n";
    if (drawn_lines_ > lines) out_ << "\x1b[" << (drawn_lines_ - lines) << "F";
    out_.flush();
    drawn_lines_ = lines;
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  std::string text = summary(rep);
  for (std::size_t k = 0; k < rep.running.size() && k < kMaxJobLines; ++k) text += ";" + job_line(rep.running[k]);
  if (text == last_text_ || now - last_plain_ < std::chrono::seconds(1)) return;
  last_text_ = text;
  last_plain_ = now;
  const double t = std::chrono::duration<double>(now - start_).count();
  out_ << "[" << fmt("%.1f", t) << " s] " << text << "\n";
  out_.flush();
}

void ProgressView::finish(const StatusReport& rep) {
  if (tty_) {
    show(rep);
    return;
  }
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  out_ << "[" << fmt("%.1f", t) << " s] " << summary(rep) << "\n";
  out_.flush();
}

void print_results_table(std::ostream& out, const Store& store, const std::string& sweep) {
  ResultFilter f;
  f.sweep = sweep;
  write_results_table(out, select_columns(results_table(store.results(f)), kSummaryColumns));
  out << "(every observable, its error and n_eff: rheosweep results --db " << store.path() << " --sweep " << sweep
      << " --format csv)\n";
}

}  // namespace rheo

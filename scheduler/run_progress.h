#pragma once
// What `rheosweep run` shows while it runs: overall done/total, then one line
// per running job (strain done / target, phase, current relative error).
// On a terminal the block is redrawn in place; otherwise (a pipe, a log
// file) each change is one plain line, at most one per second.

#include <chrono>
#include <ostream>
#include <string>

#include "scheduler/store.h"

namespace rheo {

class ProgressView {
 public:
  ProgressView(std::ostream& out, bool tty) : out_(out), tty_(tty), start_(std::chrono::steady_clock::now()) {}
  void show(const StatusReport& rep);
  // The last state, always printed (in plain mode too).
  void finish(const StatusReport& rep);

  // Text of the summary line and of one running job's line (tests).
  static std::string summary(const StatusReport& rep);
  static std::string job_line(const JobRow& row);

 private:
  std::ostream& out_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_plain_{};
  int drawn_lines_ = 0;
  std::string last_text_;
};

// The results table of one sweep (scheduler/results_format.h, as `rheosweep results`).
void print_results_table(std::ostream& out, const Store& store, const std::string& sweep);

}  // namespace rheo

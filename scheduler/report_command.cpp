// `rheosweep report`: the command around the loaders and write_report.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "scheduler/report.h"
#include "scheduler/store.h"
#include "scheduler/store_commands.h"

namespace rheo::report {

namespace {

// --out must be creatable and writable before anything is drawn: creates it
// and writes (then removes) a probe file. Returns "" or the reason.
std::string prepare_out(const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return "cannot create " + out + ": " + ec.message();
  if (!fs::is_directory(out)) return out + " is not a directory";
  const fs::path probe = fs::path(out) / ".rheosweep-report-probe";
  const bool ok = static_cast<bool>(std::ofstream(probe) << "probe");
  fs::remove(probe, ec);
  return ok ? "" : out + " is not writable";
}

}  // namespace

int run_report_command(const CommandArgs& args, const Options& options) {
  const bool from_files = !args.from_results.empty();
  Dataset data;
  try {
    if (from_files) {
      data = load_result_files(args.from_results);
    } else {
      // Store() would create a missing file; a report of a mistyped path must
      // say so instead of reporting an empty store.
      if (!std::filesystem::exists(args.db)) {
        std::cerr << "rheosweep report: --db: no such file " << args.db << "\n";
        return 2;
      }
      Store store(args.db);
      try {
        require_sweep(store, args.sweep);  // the one wording (store_commands.h)
      } catch (const StoreError& e) {
        std::cerr << "rheosweep report: " << e.what() << "\n";
        return 2;
      }
      data = load_store(store, args.sweep, args.snapshots.empty() ? args.db + ".snapshots" : args.snapshots);
      data.source = args.db;
    }
  } catch (const std::exception& e) {
    std::cerr << "rheosweep report: " << e.what() << "\n";
    return 2;
  }
  if (const std::string why = prepare_out(args.out); !why.empty()) {
    std::cerr << "rheosweep report: --out: " << why << "\n";
    return 2;
  }
  const std::string title = args.sweep.empty() ? std::filesystem::path(data.source).filename().string() : args.sweep;
  try {
    Summary s = write_report(title, data, args.out, options);
    std::cout << "report of " << (from_files ? "results " + data.source : "sweep " + args.sweep) << ": " << s.points
              << " finished results";
    if (s.unreadable) std::cout << " (" << s.unreadable << " unreadable, left out)";
    std::cout << ", " << s.snapshots << " snapshot pictures\n";
    for (const auto& f : s.figures) {
      if (f.written) std::cout << "  " << f.name << ".png/.svg";
      else std::cout << "  " << f.name << ": skipped, " << f.skip_reason;
      std::cout << "\n";
    }
    std::cout << "index: " << (std::filesystem::path(args.out) / "index.html").string() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rheosweep report: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rheo::report

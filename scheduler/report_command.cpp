// `rheosweep report`: the command around load_points and write_report.
#include <filesystem>
#include <iostream>

#include "scheduler/report.h"
#include "scheduler/store.h"
#include "scheduler/store_commands.h"

namespace rheo::report {

int run_report_command(const std::string& db_path, const std::string& sweep, const std::string& out_dir,
                       const Options& options_in) {
  try {
    // Store() would create a missing file; a report of a mistyped path must
    // say so instead of reporting an empty store.
    if (!std::filesystem::exists(db_path)) {
      std::cerr << "rheosweep report: --db: no such file " << db_path << "\n";
      return 2;
    }
    Options options = options_in;
    if (options.db_label.empty()) options.db_label = db_path;
    std::vector<Point> points;
    std::size_t unreadable = 0;
    {
      Store store(db_path);
      try {
        require_sweep(store, sweep);  // the one wording (store_commands.h)
      } catch (const StoreError& e) {
        std::cerr << "rheosweep report: " << e.what() << "\n";
        return 2;
      }
      points = load_points(store, sweep, &unreadable);
    }
    Summary s = write_report(sweep, points, out_dir, options);
    std::cout << "report of sweep " << sweep << ": " << s.points << " finished results";
    if (s.unreadable) std::cout << " (" << s.unreadable << " unreadable, left out)";
    std::cout << "\n";
    for (const auto& f : s.figures) {
      if (f.written) std::cout << "  " << f.name << ".png/.svg";
      else std::cout << "  " << f.name << ": skipped, " << f.skip_reason;
      std::cout << "\n";
    }
    std::cout << "index: " << (std::filesystem::path(out_dir) / "index.html").string() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rheosweep report: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rheo::report

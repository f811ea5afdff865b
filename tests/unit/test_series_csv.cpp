// A sampled series as CSV (worker/io/series_csv.h): every number reads back
// to the same double, columns come in the order asked, and a bad file or an
// unknown column is refused with the file, line and column named.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "worker/io/series_csv.h"

using namespace rheo;

namespace {

ScalarSeries three_samples() {
  ScalarSeries s;
  s.step = {100, 200, 300};
  s.strain = {0.01, 0.02, 0.030000000000000002};
  s.pxx = {1.0 / 3.0, 2e-300, -7.5};
  s.pyy = {2.0 / 3.0, 4e-300, 0.5};
  s.pxy = {-0.1, -0.2, -0.3};
  s.pyx = {-1.0 / 7.0, -6.02214076e23, 0.0};
  s.n_contacts = {10, 11, 12};
  s.n_sliding = {1, 2, 3};
  s.n_rattlers = {4, 5, 6};
  s.z_nr = {3.1, 3.2, 3.3};
  s.gamma_visc = {1e-9, 2e-9, 3e-9};
  s.gamma_dashpot = {4e-9, 5e-9, 6e-9};
  s.gamma_slide = {7e-9, 8e-9, 9e-9};
  s.u2 = {0.25, 0.5, 0.75};
  s.var_omega = {0.125, 0.0625, 0.03125};
  return s;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rheo-series-csv-" + std::to_string(::getpid()) + "-" + name)).string();
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

std::string refusal(const std::string& path, const std::vector<std::string>& columns) {
  try {
    io::read_series_csv(path, columns);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("series CSV: all columns read back to the same doubles", "[series_csv]") {
  const ScalarSeries s = three_samples();
  std::ostringstream out;
  io::write_series_csv(out, s);
  const std::string path = write_file("all.csv", out.str());
  const auto c = io::read_series_csv(path, io::series_columns());
  std::remove(path.c_str());
  REQUIRE(c.at("step").size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(c.at("step")[i] == static_cast<double>(s.step[i]));
    CHECK(c.at("strain")[i] == s.strain[i]);
    CHECK(c.at("sigma")[i] == -s.pyx[i]);
    CHECK(c.at("p")[i] == 0.5 * (s.pxx[i] + s.pyy[i]));
    CHECK(c.at("pxx")[i] == s.pxx[i]);
    CHECK(c.at("pyx")[i] == s.pyx[i]);
    CHECK(c.at("gamma_slide")[i] == s.gamma_slide[i]);
    CHECK(c.at("var_omega")[i] == s.var_omega[i]);
  }
  // The header names every column once, in the documented order.
  CHECK(out.str().substr(0, out.str().find('\n')) ==
        "step,strain,sigma,p,pxx,pxy,pyx,pyy,n_contacts,n_sliding,n_rattlers,z_nr,gamma_visc,gamma_dashpot,"
        "gamma_slide,u2,var_omega");
}

TEST_CASE("series CSV: chosen columns in the order asked", "[series_csv]") {
  std::ostringstream out;
  io::write_series_csv(out, three_samples(), {"sigma", "strain"});
  // 1/7 and 0.01 in their shortest round-trip forms; sigma of P_yx = 0 is 0, not -0.
  CHECK(out.str() == "sigma,strain\n0.14285714285714285,0.01\n6.02214076e+23,0.02\n0,0.030000000000000002\n");
  CHECK_THROWS_WITH(io::write_series_csv(out, three_samples(), {"strain", "tau"}),
                    Catch::Contains("--columns: unknown column 'tau'") && Catch::Contains("allowed: step, strain"));
}

TEST_CASE("series CSV: CRLF line ends and blank lines are read", "[series_csv]") {
  const std::string crlf = write_file("crlf.csv", "strain,sigma\r\n0.01,2.5\r\n\r\n0.02,-1e-3\r\n");
  const auto c = io::read_series_csv(crlf, {"sigma", "strain"});
  std::remove(crlf.c_str());
  CHECK(c.at("sigma") == std::vector<double>{2.5, -1e-3});
  CHECK(c.at("strain") == std::vector<double>{0.01, 0.02});
}

TEST_CASE("series CSV: a bad file is refused with its line", "[series_csv]") {
  const std::string missing = write_file("missing.csv", "strain,p\n0.01,1\n");
  CHECK(refusal(missing, {"strain", "sigma"}) == missing + ":1: no column 'sigma' in the header");
  const std::string short_line = write_file("short.csv", "strain,sigma\n0.01,1\n0.02\n");
  CHECK(refusal(short_line, {"sigma"}) == short_line + ":3: 1 fields, the header has 2");
  const std::string bad = write_file("bad.csv", "strain,sigma\n0.01,1x\n");
  CHECK(refusal(bad, {"sigma"}) == bad + ":2: column 'sigma': not a finite number: '1x'");
  const std::string nan = write_file("nan.csv", "strain,sigma\n0.01,nan\n");
  CHECK(refusal(nan, {"sigma"}) == nan + ":2: column 'sigma': not a finite number: 'nan'");
  const std::string trailing = write_file("trailing.csv", "strain,sigma\n0.01,1,\n");
  CHECK(refusal(trailing, {"sigma"}) == trailing + ":2: 3 fields, the header has 2");
  const std::string blank_header = write_file("blank_header.csv", "\n0.01,1\n");
  CHECK(refusal(blank_header, {"sigma"}) == blank_header + ":1: empty header line (expected column names)");
  const std::string empty = write_file("empty.csv", "");
  CHECK(refusal(empty, {"sigma"}) == empty + ":1: empty file (expected a header line)");
  for (const auto& p : {missing, short_line, bad, nan, trailing, blank_header, empty}) std::remove(p.c_str());
  CHECK(refusal("/nonexistent/series.csv", {"sigma"}) == "/nonexistent/series.csv: cannot open");
}

#pragma once
// Command-line helpers shared by the benchmarks.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rheo::bench {

// "0.05,0.1,0.2" -> {0.05, 0.1, 0.2}; an empty string is an empty list (a
// knob the run skips). Throws std::invalid_argument naming the item that is
// not a number.
inline std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (end != item.c_str() + item.size()) throw std::invalid_argument("not a number: '" + item + "' in '" + s + "'");
    v.push_back(x);
  }
  return v;
}

// parse_list for an option, each value in [lo, hi] (and an integer if asked),
// the list not empty; false after one line on stderr naming the option.
inline bool checked_list(const char* option, const std::string& text, double lo, double hi, bool integer,
                         std::vector<double>& out) {
  try {
    out = parse_list(text);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", option, e.what());
    return false;
  }
  if (out.empty()) {
    std::fprintf(stderr, "%s: empty list\n", option);
    return false;
  }
  for (double v : out)
    if (!(v >= lo && v <= hi) || (integer && v != std::floor(v))) {
      std::fprintf(stderr, "%s: %g is outside %s[%g, %g]\n", option, v, integer ? "the integers in " : "", lo, hi);
      return false;
    }
  return true;
}

}  // namespace rheo::bench

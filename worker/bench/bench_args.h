#pragma once
// Command-line helpers shared by the benchmarks.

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

}  // namespace rheo::bench

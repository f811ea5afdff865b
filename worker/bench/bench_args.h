#pragma once
// Command-line helpers shared by the benchmarks.

#include <sstream>
#include <string>
#include <vector>

namespace rheo::bench {

// "0.05,0.1,0.2" -> {0.05, 0.1, 0.2}; an empty string is an empty list (a
// knob the run skips).
inline std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) v.push_back(std::stod(item));
  return v;
}

}  // namespace rheo::bench

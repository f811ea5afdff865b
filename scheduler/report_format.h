#pragma once
// Number texts of the report, one place for every figure, table and the
// index: machine-exact for CSV, fixed decimals for legends (phi = 0.780,
// 0.800), powers of ten for rates (2×10^{-7}, gnuplot enhanced text).

#include <string>
#include <vector>

namespace rheo::report {

// Shortest text that reads back to the same double (0.79, not 0.79000000000000004).
std::string shortest(double x);

// The same, and "" for NaN (a CSV cell for a value that is not known).
std::string shortest_or_empty(double x);

// x with exactly `decimals` digits after the point.
std::string fixed(double x, int decimals);

// The fewest decimals, at least min_decimals and at most max_decimals, that
// print every value in `values` without losing a digit (to 1e-9 relative):
// {0.78, 0.8} -> 3 with min 3 (0.780, 0.800); {0.7925, 0.8} -> 4.
int common_decimals(const std::vector<double>& values, int min_decimals = 3, int max_decimals = 6);

// A rate as gnuplot enhanced text with 3 significant digits: 1e-6 ->
// "10^{-6}", 2e-7 -> "2×10^{-7}", 3.16227766e-4 -> "3.16×10^{-4}".
std::string power_of_ten(double x);

// The same as plain text for HTML and the terminal: "1e-06", "2e-07", "3.16e-04".
std::string sci(double x);

// 3 significant digits, in powers of ten away from 1, for the index's
// tables: 1.42e-04, 0.316, 13.2.
std::string sci3(double x);

// A fraction as a percentage with one decimal: 0.025 -> "2.5 %".
std::string percent(double fraction);

}  // namespace rheo::report

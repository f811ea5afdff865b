#pragma once
// How a measured value is written for a person: the mean to its error's
// second significant digit, the error to two digits. Plain decimals between
// 0.01 and 10^4 ("2.5655 ± 0.0072", "20.60 ± 0.40"), powers of ten outside
// ("2.013e-04 ± 4.1e-06"). The worker's result table and `rheosweep
// results` print with this one rule.

#include <string>

namespace rheo {

std::string with_error(double mean, double err);

}  // namespace rheo

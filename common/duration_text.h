#pragma once
// A length of time as a person reads it in a status or progress line:
// "45 s", "12 min", "3.4 h", "2.1 days" (whole seconds below 2 min, whole
// minutes below 2 h, tenths of hours below 2 days).

#include <cstdio>
#include <string>

namespace rheo {

inline std::string duration_text(double s) {
  char buf[64];
  if (s < 120)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200)
    std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else if (s < 172800)
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  else
    std::snprintf(buf, sizeof buf, "%.1f days", s / 86400);
  return buf;
}

}  // namespace rheo

#pragma once
// `rheosweep-worker analyze FILE.xyz --observables loops,connectivity,...`:
// runs microstructure groups on one configuration read from an extended XYZ
// file (worker/io/xyz.h), without integrating, and prints
//   {"observables": {...}, "functions": {...}, "notes": {...}}
// in the layout of a job's result. The snapshot group writes PREFIX.xyz,
// .contacts.dat, .png and .svg (PREFIX defaults to FILE without its
// extension, plus ".snapshot").
// Exit codes: 0 done; 2 bad input (one line on stderr: unreadable file with
// its line, unknown group); 3 the output could not be written.

#include <ostream>
#include <string>
#include <vector>

namespace rheo {

struct AnalyzeOptions {
  std::string path;
  std::vector<std::string> observables = {"correlations", "connectivity", "loops"};
  std::string snapshot_prefix;  // empty: derived from the path
};

int analyze_command(const AnalyzeOptions& o, std::ostream& out, std::ostream& err);

}  // namespace rheo

#pragma once
// The files a worker subcommand reads and writes, checked the same way by
// each (`run`, `series`): an output's directory before any work, a
// checkpoint read whole. Each failure is one line on `err`.

#include <ostream>
#include <string>

#include "common/blob.h"

namespace rheo {

// Refuses, before any work, an output whose directory is missing or not
// writable: "--out /x/r.json: directory /x does not exist". An empty path
// (no such output) is fine.
bool output_location_ok(const char* flag, const std::string& path, std::ostream& err);

// The whole file as a blob; false with "PATH: cannot open checkpoint".
bool read_checkpoint_file(const std::string& path, Blob& out, std::ostream& err);

}  // namespace rheo

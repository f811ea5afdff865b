#include "worker/run/command_files.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

namespace rheo {

namespace fs = std::filesystem;

bool output_location_ok(const char* flag, const std::string& path, std::ostream& err) {
  if (path.empty()) return true;
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  const char* why = nullptr;
  if (!fs::is_directory(dir, ec))
    why = "does not exist";
  else if (::access(dir.c_str(), W_OK | X_OK) != 0)
    why = "is not writable";
  if (!why) return true;
  err << flag << " " << path << ": directory " << dir.string() << " " << why << "\n";
  return false;
}

bool read_checkpoint_file(const std::string& path, Blob& out, std::ostream& err) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    err << path << ": cannot open checkpoint\n";
    return false;
  }
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

}  // namespace rheo

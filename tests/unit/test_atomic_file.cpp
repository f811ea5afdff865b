// common/atomic_file.h: a file replaces PATH only when every byte reached it.
// The failure that matters is the one reported late: a small write sits in a
// buffer and fails only when flushed at close (a full disk, a quota, NFS).
// PATH.tmp as a link to /dev/full shows it: the device takes open() and
// fails the first write that reaches it. The old run_command.cpp wrote
// through an ofstream whose flush and close were never checked, so it renamed
// that failed file into place and reported success.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/atomic_file.h"
#include "test_store_fixture.h"

using namespace rheo;
using rheo::test::TempDir;

namespace {
std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("atomic file: writes, then replaces the old content whole", "[io]") {
  TempDir dir;
  const std::string p = dir.file("r.json");
  REQUIRE(write_file_atomically(p, "old", 3));
  REQUIRE(write_file_atomically(p, "{\"new\": 1}\n", 11));
  CHECK(slurp(p) == "{\"new\": 1}\n");
  CHECK_FALSE(std::filesystem::exists(p + ".tmp"));
}

TEST_CASE("atomic file: a write that fails only when flushed leaves PATH as it was", "[io]") {
  REQUIRE(std::filesystem::exists("/dev/full"));
  TempDir dir;
  const std::string p = dir.file("r.json");
  REQUIRE(write_file_atomically(p, "previous result", 15));
  std::filesystem::create_symlink("/dev/full", p + ".tmp");
  const std::string small = "{\"status\": \"converged\"}\n";  // below any stream buffer: fails at flush
  std::string why;
  CHECK_FALSE(write_file_atomically(p, small.data(), small.size(), &why));
  CHECK(why.find("No space left on device") != std::string::npos);
  // The old code renamed the link into place (and reading it then never ends).
  REQUIRE_FALSE(std::filesystem::is_symlink(p));
  CHECK(slurp(p) == "previous result");
  CHECK_FALSE(std::filesystem::exists(std::filesystem::symlink_status(p + ".tmp")));
}

TEST_CASE("atomic file: a directory that does not exist is an error with the step", "[io]") {
  std::string why;
  CHECK_FALSE(write_file_atomically("/nonexistent-dir-rheo/r.json", "x", 1, &why));
  CHECK(why == "open: No such file or directory");
}

cmake_minimum_required(VERSION 3.20)
project(rheosweep VERSION 0.1.0 LANGUAGES CXX)

# The contract of the build: C++17, Release by default, warnings on, no
# downloads. Every dependency is a Debian 12 package (deploy/install-deps.sh).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# -march=native is opt-in: a sweep spread over a heterogeneous cluster must
# run one binary everywhere to keep resumed jobs bit-identical.
option(RHEO_NATIVE "Tune for the build machine (-march=native)" OFF)
if(RHEO_NATIVE)
  add_compile_options(-march=native)
endif()
# No FMA contraction: the same source must round the same way on every x86-64
# target, or a resumed job on another node would not reproduce bit for bit.
add_compile_options(-Wall -Wextra -ffp-contract=off)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(cppzmq REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # PNG snapshots (worker/io)

# Provenance baked into every result: version, commit, compiler and flags.
# The commit is read when the build runs (cmake/git_commit.cmake), the rest
# when cmake configures.
find_package(Git QUIET)
set(RHEO_GIT_COMMIT "" CACHE STRING "the commit to name in provenance where the source has no .git (default: read from git)")
add_custom_target(rheo_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/git_commit.h
          -DGIT=${GIT_EXECUTABLE} -DFIXED=${RHEO_GIT_COMMIT}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/git_commit.h
  VERBATIM)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(RHEO_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}")
if(RHEO_NATIVE)
  string(APPEND RHEO_CXX_FLAGS " -march=native")
endif()
configure_file(common/build_info.h.in ${CMAKE_BINARY_DIR}/generated/build_info.h @ONLY)

add_subdirectory(common)
add_subdirectory(net)
add_subdirectory(worker)
add_subdirectory(scheduler)

# docs/cli.md from the binaries' option definitions (tests/unit/cli_docs.sh checks it).
if(TARGET rheosweep AND TARGET rheosweep-worker)
  add_custom_target(cli_docs
    COMMAND bash ${CMAKE_SOURCE_DIR}/deploy/cli-docs.sh ${CMAKE_BINARY_DIR} > ${CMAKE_SOURCE_DIR}/docs/cli.md
    DEPENDS rheosweep rheosweep-worker
    COMMENT "Writing docs/cli.md")
endif()

enable_testing()
add_subdirectory(tests)

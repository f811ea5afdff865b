# Writes OUT, a header with rheo::build::kGitCommit, from the commit the
# source tree SRC is at when the build runs (not when it was configured), so
# that a binary built after a commit without a new cmake run still names it
# in its results' provenance. "-dirty" is appended when tracked files differ
# from that commit; "unknown" outside a git checkout. The file is rewritten
# only when its text changes, so an unchanged commit rebuilds nothing.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY "${SRC}"
  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT commit)
  set(commit "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD -- WORKING_DIRECTORY "${SRC}" RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty EQUAL 1)
    string(APPEND commit "-dirty")
  endif()
endif()
set(text "#pragma once\n// Generated at build time by cmake/git_commit.cmake: the commit this binary was built from.\nnamespace rheo::build {\ninline constexpr const char* kGitCommit = \"${commit}\";\n}  // namespace rheo::build\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()

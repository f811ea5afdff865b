# Writes OUT, a header with rheo::build::kGitCommit, from the commit the
# source tree SRC is at when the build runs (not when it was configured), so
# that a binary built after a commit without a new cmake run still names it
# in its results' provenance. "-dirty" is appended when tracked files differ
# from that commit. FIXED, when not empty, is used as it is (a build from an
# export without .git: -DRHEO_GIT_COMMIT=...); "unknown" where SRC is not
# the top of a git checkout (a tarball unpacked inside another repository
# must not name that one's commit). The file is rewritten only when its text
# changes, so an unchanged commit rebuilds nothing.
set(commit "unknown")
if(FIXED)
  set(commit "${FIXED}")
elseif(GIT)
  execute_process(COMMAND "${GIT}" rev-parse --show-toplevel WORKING_DIRECTORY "${SRC}"
    OUTPUT_VARIABLE top OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0)
    file(REAL_PATH "${top}" top)
    file(REAL_PATH "${SRC}" src)
  endif()
  if(rc EQUAL 0 AND top STREQUAL src)
    execute_process(COMMAND "${GIT}" rev-parse --short=12 HEAD WORKING_DIRECTORY "${SRC}"
      OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
    if(rc EQUAL 0 AND head)
      set(commit "${head}")
      # Refresh the index's stat data first, so that a touched but unchanged
      # file does not count; diff-index exits 1 for changes, other codes for errors.
      execute_process(COMMAND "${GIT}" update-index -q --refresh WORKING_DIRECTORY "${SRC}"
        OUTPUT_QUIET ERROR_QUIET)
      execute_process(COMMAND "${GIT}" diff-index --quiet HEAD -- WORKING_DIRECTORY "${SRC}"
        RESULT_VARIABLE dirty OUTPUT_QUIET ERROR_QUIET)
      if(dirty EQUAL 1)
        string(APPEND commit "-dirty")
      endif()
    endif()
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

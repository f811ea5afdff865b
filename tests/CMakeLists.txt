# Catch2 tests, one folder per CTest label:
#   unit        fast tests of every component (seconds), always in CI
#   validation  longer physics runs (tens of seconds)
#   service     real processes, real sockets, real SQLite files
#   stability   the numerical stability suite
#   slurm       single-node Slurm (installs slurm-wlm)
find_package(Catch2 2 REQUIRED)
include(Catch)
# The oracles the tests check the engine and the analysis against (a test
# library, linked by nothing else).
add_subdirectory(oracles)
set(RHEO_TEST_LIBS rheo_oracles rheo_worker_process rheo_net rheo_run rheo_engine rheo_analysis rheo_io rheo_geometry rheo_common)
if(TARGET rheo_scheduler)
  list(APPEND RHEO_TEST_LIBS rheo_scheduler)
endif()
# One executable per test file, so a file being edited never blocks the rest.
foreach(label unit validation service stability slurm)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*.cpp)
  foreach(src ${srcs})
    get_filename_component(stem ${src} NAME_WE)
    set(exe ${label}_${stem})
    add_executable(${exe} ${src})
    target_link_libraries(${exe} PRIVATE ${RHEO_TEST_LIBS} Catch2::Catch2WithMain)
    target_compile_definitions(${exe} PRIVATE
      RHEO_SOURCE_DIR="${CMAKE_SOURCE_DIR}" RHEO_BINARY_DIR="${CMAKE_BINARY_DIR}")
    catch_discover_tests(${exe} TEST_PREFIX "${label}.${stem}: " PROPERTIES LABELS ${label}
      DISCOVERY_TIMEOUT 60)
  endforeach()
endforeach()
# Script tests (python3-jsonschema, shell end-to-end): tests/<label>/*.sh|*.py
foreach(label unit validation service stability slurm)
  file(GLOB scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*.sh ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*.py)
  foreach(script ${scripts})
    get_filename_component(name ${script} NAME_WE)
    if(script MATCHES "\\.py$")
      add_test(NAME ${label}.${name} COMMAND /usr/bin/python3 ${script} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
    else()
      add_test(NAME ${label}.${name} COMMAND bash ${script} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
    endif()
    set_tests_properties(${label}.${name} PROPERTIES LABELS ${label})
  endforeach()
endforeach()

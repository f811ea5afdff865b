# scheduler/: store (SQLite), broker (ZeroMQ ROUTER poll loop), policy
# (leases, priorities), and the `rheosweep` command line.
file(GLOB RHEO_SCHED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER RHEO_SCHED_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
if(RHEO_SCHED_SOURCES)
  add_library(rheo_scheduler STATIC ${RHEO_SCHED_SOURCES})
  target_link_libraries(rheo_scheduler PUBLIC rheo_common rheo_net SQLite::SQLite3 cppzmq
                        PkgConfig::SODIUM Threads::Threads)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(rheosweep ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  target_link_libraries(rheosweep PRIVATE rheo_scheduler CLI11::CLI11)
endif()
# Benchmarks that need the scheduler (docs/performance.md): one executable
# each; they drive real workers in-process, so they may use every worker layer.
file(GLOB RHEO_SCHED_BENCH CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
foreach(src ${RHEO_SCHED_BENCH})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rheo_scheduler rheo_worker_process rheo_run rheo_common CLI11::CLI11)
endforeach()

# worker/: geometry (configuration, Lees-Edwards box), engine (physics
# kernels, no I/O, no JSON), analysis (estimators and microstructure, apart
# from integration), io (configuration files and pictures), run (the job
# runner that ties them to the job/result contract), process (the worker's
# messaging), and the rheosweep-worker executable. Each library names what
# it uses; tests/unit/include_layers.py checks the includes against the same
# layers (README.md "Layout").

# A folder of .cpp files becomes one static library.
function(rheo_folder_library name folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_link_libraries(${name} PUBLIC ${ARGN})
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  else()
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE ${ARGN})
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR})
  endif()
endfunction()

rheo_folder_library(rheo_geometry geometry)
rheo_folder_library(rheo_engine engine rheo_geometry rheo_common_types Eigen3::Eigen Threads::Threads)
# The integrator's closing kick is vectorised through `#pragma omp simd` (no
# OpenMP runtime: -fopenmp-simd only reads the pragmas). Threads within a job
# are the engine's own team (worker/engine/thread_team.h).
target_compile_options(rheo_engine PRIVATE -fopenmp-simd)
rheo_folder_library(rheo_analysis analysis rheo_geometry rheo_common_types Eigen3::Eigen)
rheo_folder_library(rheo_io io rheo_analysis rheo_geometry rheo_common PkgConfig::CAIRO)
rheo_folder_library(rheo_run run rheo_engine rheo_analysis rheo_io rheo_geometry rheo_common)
rheo_folder_library(rheo_worker_process process rheo_run rheo_engine rheo_net rheo_common cppzmq Threads::Threads)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(rheosweep-worker ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  target_link_libraries(rheosweep-worker PRIVATE rheo_worker_process rheo_run rheo_common CLI11::CLI11)
endif()

# Benchmarks: programs that print figures, run on demand (docs/performance.md).
file(GLOB RHEO_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
foreach(src ${RHEO_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rheo_run rheo_engine rheo_analysis rheo_geometry rheo_common CLI11::CLI11)
endforeach()

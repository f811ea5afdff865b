# The oracles: obviously correct all-pairs O(N^2) evaluations written straight
# from docs/model.md (contact forces, one dynamics step, the measured
# observables) and docs/analysis.md (loops, correlations, coarse-grained
# contacts), sharing no code with the engine's
# contact law or the analysis they check (docs/model.md "Oracles"). A test
# library: linked only by tests/, never by a production library
# (tests/unit/include_layers.py places this folder above the worker layers).
file(GLOB RHEO_ORACLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rheo_oracles STATIC ${RHEO_ORACLE_SOURCES})
target_include_directories(rheo_oracles PUBLIC ${CMAKE_SOURCE_DIR})
# engine: the State it reads; analysis: the ContactNetwork the loop oracle counts on.
target_link_libraries(rheo_oracles PUBLIC rheo_engine rheo_analysis rheo_geometry)

# rheo_common_types: the plain types every layer shares (job spec, result,
# binary blobs, protocol constants, the stopping rule's floor). Headers only,
# no JSON, so that the physics kernels can use them and stay free of I/O.
add_library(rheo_common_types INTERFACE)
target_include_directories(rheo_common_types INTERFACE ${CMAKE_SOURCE_DIR})

# rheo_common: JSON conversion and validation of those types, protocol
# messages, logging setup, CLI helpers. Everything that crosses a process
# boundary.
file(GLOB RHEO_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rheo_common STATIC ${RHEO_COMMON_SOURCES})
target_include_directories(rheo_common PUBLIC ${CMAKE_BINARY_DIR}/generated)
add_dependencies(rheo_common rheo_git_commit)  # generated/git_commit.h
target_link_libraries(rheo_common PUBLIC rheo_common_types nlohmann_json::nlohmann_json spdlog::spdlog CLI11::CLI11)

# rheo_common: job and result types, JSON conversion, validation, protocol
# messages, logging setup. Everything that crosses a process boundary.
file(GLOB RHEO_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rheo_common STATIC ${RHEO_COMMON_SOURCES})
target_include_directories(rheo_common PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rheo_common PUBLIC nlohmann_json::nlohmann_json spdlog::spdlog CLI11::CLI11)

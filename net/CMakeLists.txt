# rheo_net: what both ends of the ZeroMQ conversation share below the
# protocol's meaning: the frames of a message on a socket (wire) and CURVE key
# files (curve_keys). Used by worker/process and scheduler alike.
file(GLOB RHEO_NET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rheo_net STATIC ${RHEO_NET_SOURCES})
target_link_libraries(rheo_net PUBLIC rheo_common cppzmq PkgConfig::SODIUM)

# dds: the Fast DDS implementation of the transport (common/transport): the QoS profiles
# (config/qos.xml, compiled in), participant creation, topic names, the conversions between the
# generated wire types (idl/) and the core's structs, and the process plumbing every runtime
# binary shares. Only the process adapters (agent/, world_sim/, launcher/) link it.

# DDS Security's fleet directory (security.hpp) is made and checked with OpenSSL's libcrypto.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# The QoS profile file is compiled in, so the loopback-only default is always in force.
set(QOS_XML ${PROJECT_SOURCE_DIR}/config/qos.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${QOS_XML})
file(READ ${QOS_XML} UAVINSPECT_QOS_XML)
configure_file(src/embedded_qos.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_qos.cpp @ONLY)

add_library(uavinspect_dds STATIC
  src/participant.cpp
  src/content_filter.cpp
  src/discovery_server.cpp
  src/agent_link.cpp
  src/world_link.cpp
  src/convert.cpp
  src/type_objects.cpp
  src/process.cpp
  src/sender_check.cpp
  src/security.cpp
  src/secure_qos.cpp
  src/keys.cpp
  src/fleet_crypto.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_qos.cpp)
target_include_directories(uavinspect_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uavinspect_dds PUBLIC uavinspect_msgs uavinspect_transport uavinspect_scenario
  uavinspect_process nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto uavinspect_warnings)

# Tests of the distributed runtime (built with UAVINSPECT_BUILD_DDS). test_quadrotor and
# test_agent_node need no DDS at all; test_runtime starts the real processes on loopback.

add_executable(test_quadrotor ${PROJECT_SOURCE_DIR}/tests/test_quadrotor.cpp)
target_link_libraries(test_quadrotor PRIVATE uavinspect_core GTest::gtest_main uavinspect_warnings)
gtest_discover_tests(test_quadrotor DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_executable(test_agent_node test_agent_node.cpp)
target_link_libraries(test_agent_node PRIVATE uavinspect_agent_node uavinspect_world_core
  GTest::gtest_main uavinspect_warnings)
gtest_discover_tests(test_agent_node DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_executable(test_runtime test_runtime.cpp)
target_link_libraries(test_runtime PRIVATE uavinspect_dds nlohmann_json::nlohmann_json
  GTest::gtest_main uavinspect_warnings)
target_compile_definitions(test_runtime PRIVATE
  UAVINSPECT_LAUNCHER_BIN="$<TARGET_FILE:uavinspect>"
  UAVINSPECT_WORLD_BIN="$<TARGET_FILE:uavinspect-world>"
  UAVINSPECT_AGENT_BIN="$<TARGET_FILE:uavinspect-agent>")
add_dependencies(test_runtime uavinspect uavinspect-world uavinspect-agent)
# Each case runs the processes of a whole (short) mission; RUN_SERIAL keeps two of them from
# sharing the 2 cores of CI at once, which would only make them slower.
gtest_discover_tests(test_runtime DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS integration)

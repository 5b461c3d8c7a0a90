# Tests of the distributed runtime over real Fast DDS: test_runtime starts the real processes on
# loopback.
add_executable(test_runtime test_runtime.cpp)
target_link_libraries(test_runtime PRIVATE uavinspect_dds uavinspect_mission nlohmann_json::nlohmann_json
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

# A run signalled half way (the launcher, the world, uavinspect-sim) leaves a complete results
# directory.
add_executable(test_signalled_runs test_signalled_runs.cpp)
target_include_directories(test_signalled_runs PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(test_signalled_runs PRIVATE uavinspect_dds nlohmann_json::nlohmann_json
  GTest::gtest_main uavinspect_warnings)
target_compile_definitions(test_signalled_runs PRIVATE
  UAVINSPECT_LAUNCHER_BIN="$<TARGET_FILE:uavinspect>"
  UAVINSPECT_WORLD_BIN="$<TARGET_FILE:uavinspect-world>"
  UAVINSPECT_AGENT_BIN="$<TARGET_FILE:uavinspect-agent>"
  UAVINSPECT_SIM_BIN="$<TARGET_FILE:uavinspect-sim>")
add_dependencies(test_signalled_runs uavinspect uavinspect-world uavinspect-agent uavinspect-sim)
gtest_discover_tests(test_signalled_runs DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS integration)

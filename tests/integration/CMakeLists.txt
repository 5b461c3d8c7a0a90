# Tests of the distributed runtime over real Fast DDS: test_runtime starts the real processes on
# loopback.
add_executable(test_runtime test_runtime.cpp)
target_link_libraries(test_runtime PRIVATE uavinspect_dds uavinspect_mission nlohmann_json::nlohmann_json
  GTest::gtest_main uavinspect_warnings)
target_compile_definitions(test_runtime PRIVATE
  UAVINSPECT_LAUNCHER_BIN="$<TARGET_FILE:uavinspect>"
  UAVINSPECT_WORLD_BIN="$<TARGET_FILE:uavinspect-world>"
  UAVINSPECT_AGENT_BIN="$<TARGET_FILE:uavinspect-agent>"
  UAVINSPECT_ROGUE_BIN="$<TARGET_FILE:uavinspect-rogue>")
add_dependencies(test_runtime uavinspect uavinspect-world uavinspect-agent uavinspect-rogue)
# Each case runs the processes of a whole (short) mission; RUN_SERIAL keeps two of them from
# sharing the 2 cores of CI at once, which would only make them slower.
gtest_discover_tests(test_runtime DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${UAVINSPECT_TIMEOUT_600} RUN_SERIAL TRUE LABELS integration)

# One bounded test per fault class (crash, hang, stop/continue, restart, datagram
# loss), each on its own domain; also label `faults`.
add_executable(test_runtime_faults test_runtime_faults.cpp)
target_link_libraries(test_runtime_faults PRIVATE uavinspect_dds nlohmann_json::nlohmann_json
  GTest::gtest_main uavinspect_warnings)
target_compile_definitions(test_runtime_faults PRIVATE
  UAVINSPECT_LAUNCHER_BIN="$<TARGET_FILE:uavinspect>"
  UAVINSPECT_WORLD_BIN="$<TARGET_FILE:uavinspect-world>"
  UAVINSPECT_AGENT_BIN="$<TARGET_FILE:uavinspect-agent>")
add_dependencies(test_runtime_faults uavinspect uavinspect-world uavinspect-agent)
gtest_discover_tests(test_runtime_faults DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${UAVINSPECT_TIMEOUT_900} RUN_SERIAL TRUE LABELS "integration;faults")
# `uavinspect run --view`: byte-identical lock-step results with and without watching, the server
# on 127.0.0.1 only, the stream's content (test_live_view); the live page in headless chromium
# against a running mission (test_live_browser, label browser, run serially like the integration tests; skips without chromium).
add_executable(test_live_view test_live_view.cpp)
target_link_libraries(test_live_view PRIVATE uavinspect_dds PkgConfig::HTTPLIB
  nlohmann_json::nlohmann_json GTest::gtest_main uavinspect_warnings)
add_executable(test_live_browser test_live_browser.cpp)
target_link_libraries(test_live_browser PRIVATE uavinspect_dds uavinspect_test_browser
  nlohmann_json::nlohmann_json GTest::gtest_main uavinspect_warnings)
foreach(t test_live_view test_live_browser)
  target_compile_definitions(${t} PRIVATE
    UAVINSPECT_LAUNCHER_BIN="$<TARGET_FILE:uavinspect>"
    UAVINSPECT_WORLD_BIN="$<TARGET_FILE:uavinspect-world>"
    UAVINSPECT_AGENT_BIN="$<TARGET_FILE:uavinspect-agent>"
    UAVINSPECT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(${t} uavinspect uavinspect-world uavinspect-agent)
endforeach()
gtest_discover_tests(test_live_view DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${UAVINSPECT_TIMEOUT_600} RUN_SERIAL TRUE LABELS integration)
gtest_discover_tests(test_live_browser DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${UAVINSPECT_TIMEOUT_600} RUN_SERIAL TRUE LABELS browser)
# The attacker of the security tests: forges and eavesdrops on a mission's domain.
add_executable(uavinspect-rogue rogue.cpp)
target_link_libraries(uavinspect-rogue PRIVATE uavinspect_dds CLI11::CLI11
  nlohmann_json::nlohmann_json uavinspect_warnings)
# DDS Security, the sender check and the plausibility checks over real processes (test_security).
add_executable(test_security test_security.cpp)
target_link_libraries(test_security PRIVATE uavinspect_dds uavinspect_mission
  nlohmann_json::nlohmann_json GTest::gtest_main uavinspect_warnings)
target_compile_definitions(test_security PRIVATE
  UAVINSPECT_LAUNCHER_BIN="$<TARGET_FILE:uavinspect>"
  UAVINSPECT_WORLD_BIN="$<TARGET_FILE:uavinspect-world>"
  UAVINSPECT_AGENT_BIN="$<TARGET_FILE:uavinspect-agent>"
  UAVINSPECT_ROGUE_BIN="$<TARGET_FILE:uavinspect-rogue>")
add_dependencies(test_security uavinspect uavinspect-world uavinspect-agent uavinspect-rogue)
gtest_discover_tests(test_security DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${UAVINSPECT_TIMEOUT_900} RUN_SERIAL TRUE LABELS integration)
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
  PROPERTIES TIMEOUT ${UAVINSPECT_TIMEOUT_600} RUN_SERIAL TRUE LABELS integration)

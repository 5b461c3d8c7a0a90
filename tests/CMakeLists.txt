include(GoogleTest)

# The tests mirror the tree: tests/<component>/test_*.cpp for each component of common/ (see
# common/CMakeLists.txt for the order), tests/nodes for the DDS-free process logic, tests/launcher,
# tests/tools, tests/integration for the real processes over DDS. Each executable links only the
# library it tests, so that editing one area does not relink the others; tests/support holds the
# helpers they share.

# Per-test time limits [s]: hang guards, not timing assertions. The sanitizer builds run 3-10x
# slower (the airborne-scan test took > 600 s under ASan+UBSan on a loaded 2-core machine), so
# their limits are 4x.
if(UAVINSPECT_SANITIZE OR UAVINSPECT_TSAN)
  set(UAVINSPECT_TIMEOUT_SCALE 4)
else()
  set(UAVINSPECT_TIMEOUT_SCALE 1)
endif()
foreach(t 300 600 900)
  math(EXPR UAVINSPECT_TIMEOUT_${t} "${t} * ${UAVINSPECT_TIMEOUT_SCALE}")
endforeach()

# uavinspect_test(FOLDER NAME LIBS ...): tests/FOLDER/NAME.cpp as the executable NAME.
function(uavinspect_test folder name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${folder}/${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main uavinspect_warnings)
  target_compile_definitions(${name} PRIVATE
    UAVINSPECT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    UAVINSPECT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${UAVINSPECT_TIMEOUT_600})
endfunction()

uavinspect_test(geometry test_polytope_voronoi LIBS uavinspect_geometry)
uavinspect_test(density test_density LIBS uavinspect_density)
uavinspect_test(object test_object_model LIBS uavinspect_object)
uavinspect_test(object test_surface_distance LIBS uavinspect_object)
uavinspect_test(object test_winding_tree LIBS uavinspect_object)
uavinspect_test(object test_orientation LIBS uavinspect_object)
uavinspect_test(camera test_camera LIBS uavinspect_camera)
uavinspect_test(config test_config LIBS uavinspect_config)
uavinspect_test(scenario test_scenario LIBS uavinspect_scenario)
uavinspect_test(scenario test_object_rotate LIBS uavinspect_scenario)
uavinspect_test(scenario test_tour_limit LIBS uavinspect_scenario)
uavinspect_test(paper test_inspection LIBS uavinspect_paper)
uavinspect_test(paper test_control LIBS uavinspect_paper)
uavinspect_test(paper test_dynamics LIBS uavinspect_paper)
uavinspect_test(paper test_quadrotor LIBS uavinspect_paper)
uavinspect_test(planning test_velocity_filter LIBS uavinspect_planning)
uavinspect_test(planning test_goal_policy LIBS uavinspect_planning)
uavinspect_test(planning test_routing LIBS uavinspect_scenario)
uavinspect_test(planning test_routing_segments LIBS uavinspect_planning)
# The tour baseline's sparse planner at 20,000 targets and against the dense one.
uavinspect_test(planning test_tour_large LIBS uavinspect_planning)
target_include_directories(test_routing_segments PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/object)
uavinspect_test(planning test_complete_law LIBS uavinspect_mission)
uavinspect_test(transport test_memory_bus LIBS uavinspect_transport)
uavinspect_test(transport test_send_queue LIBS uavinspect_transport)
uavinspect_test(mission test_mission LIBS uavinspect_mission nlohmann_json::nlohmann_json)
uavinspect_test(mission test_partial_results LIBS uavinspect_mission nlohmann_json::nlohmann_json)
uavinspect_test(mission test_airborne_scan LIBS uavinspect_mission nlohmann_json::nlohmann_json)
# The autopilot, the proximity sensor, lost peers, and missions with crashed, hung, restarted
# agents, loss, delay and partitions over the in-memory bus.
uavinspect_test(mission test_faults LIBS uavinspect_mission)
uavinspect_test(mission test_camera_rule LIBS uavinspect_mission)
# The process logic without DDS: AgentNode and WorldCore over the in-memory bus.
uavinspect_test(nodes test_agent_node LIBS uavinspect_mission)
uavinspect_test(nodes test_plausibility LIBS uavinspect_mission)
uavinspect_test(nodes test_agent_driver LIBS uavinspect_mission)
uavinspect_test(nodes test_hold_watch LIBS uavinspect_world_core)
# What the launcher adds to runtime.json (no DDS in the library itself).
uavinspect_test(launcher test_launcher_report LIBS uavinspect_launcher_core)
uavinspect_test(launcher test_launcher_restart LIBS uavinspect_launcher_core)
# Runs the built uavinspect-plot (and gnuplot) on small results directories it makes with the core.
uavinspect_test(tools test_camera_check LIBS uavinspect_camera_check_command)
uavinspect_test(tools test_plot LIBS uavinspect_mission)
add_dependencies(test_plot uavinspect-plot)
target_compile_definitions(test_plot PRIVATE UAVINSPECT_PLOT_EXE="$<TARGET_FILE:uavinspect-plot>")

# uavinspect-sim --faults: loss + delay reproducible byte for byte, a healed partition.
add_test(NAME Tools.SimFaultsLossDelayReproducibleAndPartitionHealed
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim_faults_reproducible.sh $<TARGET_FILE:uavinspect-sim>
          ${CMAKE_CURRENT_BINARY_DIR}/sim-faults)
set_tests_properties(Tools.SimFaultsLossDelayReproducibleAndPartitionHealed PROPERTIES
  TIMEOUT ${UAVINSPECT_TIMEOUT_300} LABELS faults)

# uavinspect-view: the page's data and its errors (test_viewer), and the page in headless
# chromium (test_viewer_browser, label `browser`; skips where chromium is not installed).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(PNG REQUIRED)
add_library(uavinspect_test_browser STATIC support/browser/chromium.cpp)
target_include_directories(uavinspect_test_browser PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(uavinspect_test_browser PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE OpenSSL::Crypto PNG::PNG uavinspect_warnings)
uavinspect_test(tools test_viewer LIBS uavinspect_mission uavinspect_test_browser)
add_dependencies(test_viewer uavinspect-view)
target_compile_definitions(test_viewer PRIVATE UAVINSPECT_VIEW_EXE="$<TARGET_FILE:uavinspect-view>")
add_executable(test_viewer_browser tools/test_viewer_browser.cpp)
target_link_libraries(test_viewer_browser PRIVATE uavinspect_test_browser GTest::gtest_main
                      uavinspect_warnings)
add_dependencies(test_viewer_browser uavinspect-view uavinspect-sim)
target_compile_definitions(test_viewer_browser PRIVATE
  UAVINSPECT_BINARY_DIR="${PROJECT_BINARY_DIR}"
  UAVINSPECT_VIEW_EXE="$<TARGET_FILE:uavinspect-view>"
  UAVINSPECT_SIM_EXE="$<TARGET_FILE:uavinspect-sim>")
gtest_discover_tests(test_viewer_browser DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT ${UAVINSPECT_TIMEOUT_300} LABELS browser)

# The launcher's DDS-free pieces and its live server (cpp-httplib, also the test's client).
uavinspect_test(launcher test_launcher_live LIBS uavinspect_launcher_core uavinspect_live_server
                PkgConfig::HTTPLIB)

# The distributed runtime over real DDS: only with the Fast DDS processes.
if(UAVINSPECT_BUILD_DDS)
  # The project's content filters on serialized samples (no participant, no network).
  uavinspect_test(dds test_content_filter LIBS uavinspect_dds)
  # The Discovery Server's address checks (the server itself: Runtime.TwentyAgentProcesses...).
  uavinspect_test(dds test_discovery LIBS uavinspect_dds)
  # The generated type objects, registered once per process (idl/register_once.cmake).
  uavinspect_test(dds test_type_objects LIBS uavinspect_msgs)
  # The liveliness and lease a participant derives from the team's size; the writer registry.
  uavinspect_test(dds test_team_qos LIBS uavinspect_dds)
  # The `uavinspect` command line: subcommands, aliases, and the table of bad invocations.
  uavinspect_test(launcher test_launcher_cli)
  add_dependencies(test_launcher_cli uavinspect uavinspect-sim uavinspect-view)
  target_compile_definitions(test_launcher_cli PRIVATE
    UAVINSPECT_LAUNCHER_BIN="$<TARGET_FILE:uavinspect>"
    UAVINSPECT_SIM_EXE="$<TARGET_FILE:uavinspect-sim>"
    UAVINSPECT_VIEW_EXE="$<TARGET_FILE:uavinspect-view>")
  add_subdirectory(integration)
endif()

# Style, part of every CI run (docs/architecture.md, "Checks"): every tracked C++ file as
# clang-format writes it, and no function body over 80 lines without a "long function:" reason.
find_program(UAVINSPECT_CLANG_FORMAT clang-format)
if(UAVINSPECT_CLANG_FORMAT)
  add_test(NAME Style.EveryFileIsClangFormatted COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format)
endif()
add_test(NAME Style.NoFunctionOver80Lines COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/long-functions)

# scripts/experiments' tables (docs/results.md): ratios and shares from made-up runs, by hand.
add_test(NAME Scripts.ExperimentsTablesGiveTheTourRatioPerPlacementAndItsMean
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_experiments_tables.py)

# The dependency order of docs/architecture.md, checked by text on the source tree, and the check
# itself on a tree with deliberately wrong includes (it must fail there).
add_test(NAME Architecture.LayerOrder
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.cmake)
add_test(NAME Architecture.WrongIncludeIsCaught
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/architecture/wrong_tree -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.cmake)
add_test(NAME Architecture.DiagramIsTheCheckedTable
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DDOT=${PROJECT_BINARY_DIR}/architecture.dot
          -DCHECK_DOT=${PROJECT_SOURCE_DIR}/docs/architecture.dot
          -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.cmake)
set_tests_properties(Architecture.WrongIncludeIsCaught PROPERTIES
  PASS_REGULAR_EXPRESSION "2 forbidden include\\(s\\).*geometry/src/upward.cpp: includes a header of 'planning'.*paper/src/dds_in_core.cpp: includes Fast DDS")

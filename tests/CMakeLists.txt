include(GoogleTest)

# One executable per area; each links only the library it tests so that editing one area does not
# relink the others.
function(uavinspect_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main uavinspect_warnings)
  target_compile_definitions(${name} PRIVATE
    UAVINSPECT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    UAVINSPECT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

uavinspect_test(test_polytope_voronoi LIBS uavinspect_geometry)
uavinspect_test(test_density LIBS uavinspect_geometry)
uavinspect_test(test_object_model LIBS uavinspect_object)
uavinspect_test(test_surface_distance LIBS uavinspect_object)
uavinspect_test(test_config LIBS uavinspect_config)
uavinspect_test(test_inspection LIBS uavinspect_core)
uavinspect_test(test_control LIBS uavinspect_core)
uavinspect_test(test_dynamics LIBS uavinspect_core)
uavinspect_test(test_mission LIBS uavinspect_core nlohmann_json::nlohmann_json)
uavinspect_test(test_complete_law LIBS uavinspect_core)
# Runs the built uavinspect-plot (and gnuplot) on small results directories it makes with the core.
uavinspect_test(test_plot LIBS uavinspect_core)
add_dependencies(test_plot uavinspect-plot)
target_compile_definitions(test_plot PRIVATE UAVINSPECT_PLOT_EXE="$<TARGET_FILE:uavinspect-plot>")

# uavinspect-view: the page's data and its errors (test_viewer), and the page in headless
# chromium (test_viewer_browser, label `browser`; skips where chromium is not installed).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(PNG REQUIRED)
add_library(uavinspect_test_browser STATIC browser/chromium.cpp)
target_include_directories(uavinspect_test_browser PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uavinspect_test_browser PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE OpenSSL::Crypto PNG::PNG uavinspect_warnings)
uavinspect_test(test_viewer LIBS uavinspect_core uavinspect_test_browser)
add_dependencies(test_viewer uavinspect-view)
target_compile_definitions(test_viewer PRIVATE UAVINSPECT_VIEW_EXE="$<TARGET_FILE:uavinspect-view>")
add_executable(test_viewer_browser test_viewer_browser.cpp)
target_link_libraries(test_viewer_browser PRIVATE uavinspect_test_browser GTest::gtest_main
                      uavinspect_warnings)
add_dependencies(test_viewer_browser uavinspect-view uavinspect-sim)
target_compile_definitions(test_viewer_browser PRIVATE
  UAVINSPECT_BINARY_DIR="${PROJECT_BINARY_DIR}"
  UAVINSPECT_VIEW_EXE="$<TARGET_FILE:uavinspect-view>"
  UAVINSPECT_SIM_EXE="$<TARGET_FILE:uavinspect-sim>")
gtest_discover_tests(test_viewer_browser DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS browser)

# The distributed runtime (issue 4): only with the Fast DDS processes.
if(UAVINSPECT_BUILD_DDS)
  # What the launcher adds to runtime.json (no DDS in the library itself).
  uavinspect_test(test_launcher_report LIBS uavinspect_launcher_report)
  add_subdirectory(integration)
endif()

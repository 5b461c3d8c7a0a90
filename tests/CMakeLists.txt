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
uavinspect_test(test_winding_tree LIBS uavinspect_object)
uavinspect_test(test_config LIBS uavinspect_config)
uavinspect_test(test_inspection LIBS uavinspect_core)
uavinspect_test(test_control LIBS uavinspect_core)
uavinspect_test(test_dynamics LIBS uavinspect_core)
uavinspect_test(test_mission LIBS uavinspect_core nlohmann_json::nlohmann_json)
uavinspect_test(test_complete_law LIBS uavinspect_core)
uavinspect_test(test_routing LIBS uavinspect_core)
# Runs the built uavinspect-plot (and gnuplot) on small results directories it makes with the core.
uavinspect_test(test_plot LIBS uavinspect_core)
add_dependencies(test_plot uavinspect-plot)
target_compile_definitions(test_plot PRIVATE UAVINSPECT_PLOT_EXE="$<TARGET_FILE:uavinspect-plot>")

# The distributed runtime (issue 4): only with the Fast DDS processes.
if(UAVINSPECT_BUILD_DDS)
  # What the launcher adds to runtime.json (no DDS in the library itself).
  uavinspect_test(test_launcher_report LIBS uavinspect_launcher_report)
  add_subdirectory(integration)
endif()

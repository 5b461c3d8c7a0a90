add_executable(bench_agent_step bench_agent_step.cpp)
target_link_libraries(bench_agent_step PRIVATE uavinspect_agent benchmark::benchmark uavinspect_warnings)
# The configs it runs are read from the source tree.
target_compile_definitions(bench_agent_step PRIVATE UAVINSPECT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Geometric queries and the routing graph's build; uses the tests' mesh fixtures.
add_executable(bench_geometry bench_geometry.cpp)
target_include_directories(bench_geometry PRIVATE ${PROJECT_SOURCE_DIR}/tests/object)
target_link_libraries(bench_geometry PRIVATE uavinspect_scenario benchmark::benchmark uavinspect_warnings)

# The centralised tour baseline's planners (dense and sparse); uses the tests' tour world.
add_executable(bench_tour bench_tour.cpp)
target_include_directories(bench_tour PRIVATE ${PROJECT_SOURCE_DIR}/tests/planning)
target_link_libraries(bench_tour PRIVATE uavinspect_planning benchmark::benchmark uavinspect_warnings)

# Constructing the generated wire types (the type-object registration they call).
if(UAVINSPECT_BUILD_DDS)
  add_executable(bench_messages bench_messages.cpp)
  target_link_libraries(bench_messages PRIVATE uavinspect_msgs benchmark::benchmark uavinspect_warnings)
endif()

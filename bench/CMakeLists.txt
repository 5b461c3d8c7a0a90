add_executable(bench_agent_step bench_agent_step.cpp)
target_link_libraries(bench_agent_step PRIVATE uavinspect_agent benchmark::benchmark uavinspect_warnings)

# Geometric queries and the routing graph's build; uses the tests' mesh fixtures.
add_executable(bench_geometry bench_geometry.cpp)
target_include_directories(bench_geometry PRIVATE ${PROJECT_SOURCE_DIR}/tests/object)
target_link_libraries(bench_geometry PRIVATE uavinspect_scenario benchmark::benchmark uavinspect_warnings)

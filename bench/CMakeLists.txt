add_executable(bench_agent_step bench_agent_step.cpp)
target_link_libraries(bench_agent_step PRIVATE uavinspect_agent benchmark::benchmark uavinspect_warnings)
# The configs it runs are read from the source tree.
target_compile_definitions(bench_agent_step PRIVATE UAVINSPECT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

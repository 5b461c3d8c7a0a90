# launcher: `uavinspect run CONFIG ...` starts the world simulator and N agents (docs/runtime.md).
add_executable(uavinspect main.cpp supervisor.cpp)
target_link_libraries(uavinspect PRIVATE uavinspect_dds CLI11::CLI11 nlohmann_json::nlohmann_json
  Threads::Threads uavinspect_warnings)
# Default locations of the two programs it starts (override with --world-bin / --agent-bin).
target_compile_definitions(uavinspect PRIVATE
  UAVINSPECT_WORLD_BIN="$<TARGET_FILE:uavinspect-world>"
  UAVINSPECT_AGENT_BIN="$<TARGET_FILE:uavinspect-agent>")
add_dependencies(uavinspect uavinspect-world uavinspect-agent)

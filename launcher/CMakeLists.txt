# launcher: `uavinspect run CONFIG ...` starts the world simulator and N agents (docs/runtime.md).
# report (no DDS): what the launcher adds to runtime.json, and its --restart policy; the unit
# tests link it.
add_library(uavinspect_launcher_report STATIC src/report.cpp src/restart.cpp)
target_include_directories(uavinspect_launcher_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uavinspect_launcher_report PUBLIC nlohmann_json::nlohmann_json
  uavinspect_base PRIVATE uavinspect_warnings)

if(UAVINSPECT_BUILD_DDS)
  add_executable(uavinspect src/main.cpp src/supervisor.cpp)
  target_link_libraries(uavinspect PRIVATE uavinspect_launcher_report uavinspect_dds CLI11::CLI11
    nlohmann_json::nlohmann_json Threads::Threads uavinspect_warnings)
  # Default locations of the two programs it starts (override with --world-bin / --agent-bin).
  target_compile_definitions(uavinspect PRIVATE
    UAVINSPECT_WORLD_BIN="$<TARGET_FILE:uavinspect-world>"
    UAVINSPECT_AGENT_BIN="$<TARGET_FILE:uavinspect-agent>")
  add_dependencies(uavinspect uavinspect-world uavinspect-agent)
endif()

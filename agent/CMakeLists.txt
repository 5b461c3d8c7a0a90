# agent: one UAV's controller as a process. agent_node (no DDS; built with or without Fast DDS)
# is the logic the tests drive; dds_agent is the thin adapter; main parses the command line.
if(UAVINSPECT_BUILD_DDS)
  add_executable(uavinspect-agent src/main.cpp src/dds_agent.cpp)
  target_link_libraries(uavinspect-agent PRIVATE uavinspect_agent_node uavinspect_dds CLI11::CLI11
    nlohmann_json::nlohmann_json Threads::Threads uavinspect_warnings)
endif()

# world_sim: the world simulator process. world_core (no DDS; built with or without Fast DDS) is
# the logic the tests drive; dds_world is the thin adapter; main parses the command line.
if(UAVINSPECT_BUILD_DDS)
  add_executable(uavinspect-world src/main.cpp src/dds_world.cpp)
  target_link_libraries(uavinspect-world PRIVATE uavinspect_world_core uavinspect_dds CLI11::CLI11
    nlohmann_json::nlohmann_json Threads::Threads uavinspect_warnings)
endif()

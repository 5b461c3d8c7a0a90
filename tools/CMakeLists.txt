add_executable(uavinspect-sim uavinspect_sim.cpp)
target_link_libraries(uavinspect-sim PRIVATE uavinspect_core CLI11::CLI11 uavinspect_warnings)

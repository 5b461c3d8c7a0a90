add_executable(uavinspect-sim uavinspect_sim.cpp)
target_link_libraries(uavinspect-sim PRIVATE uavinspect_mission CLI11::CLI11 uavinspect_warnings)

# Figures from results directories (docs/figures.md). Reads files only: it needs the base's
# headers (uavinspect::InputError) but links none of the core's libraries.
add_executable(uavinspect-plot uavinspect_plot.cpp)
target_link_libraries(uavinspect-plot PRIVATE uavinspect_base nlohmann_json::nlohmann_json CLI11::CLI11 uavinspect_warnings)

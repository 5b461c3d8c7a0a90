add_executable(uavinspect-sim uavinspect_sim.cpp setup_progress.cpp)
target_link_libraries(uavinspect-sim PRIVATE uavinspect_core CLI11::CLI11 uavinspect_warnings)

# Figures from results directories (docs/figures.md). Reads files only: it needs the core's
# headers (uavinspect::InputError) but links none of its libraries.
add_executable(uavinspect-plot uavinspect_plot.cpp)
target_include_directories(uavinspect-plot PRIVATE ${PROJECT_SOURCE_DIR}/common/include)
target_link_libraries(uavinspect-plot PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json CLI11::CLI11 uavinspect_warnings)

add_executable(uavinspect-sim uavinspect_sim.cpp setup_progress.cpp)
target_link_libraries(uavinspect-sim PRIVATE uavinspect_mission uavinspect_process uavinspect_warnings)

# Reading a results directory, for the tools that draw one (plot, view). Files only: it needs
# the base's headers (uavinspect::InputError) but links none of the core's libraries.
add_library(uavinspect_run_files STATIC run_files.cpp)
target_include_directories(uavinspect_run_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uavinspect_run_files PUBLIC uavinspect_base nlohmann_json::nlohmann_json
                      PRIVATE uavinspect_warnings)

# Figures from results directories (docs/figures.md).
add_executable(uavinspect-plot uavinspect_plot.cpp)
target_link_libraries(uavinspect-plot PRIVATE uavinspect_run_files uavinspect_process uavinspect_warnings)

# The 3D viewer: one self-contained HTML page per results directory (docs/viewer.md).
add_subdirectory(viewer)
add_executable(uavinspect-view uavinspect_view.cpp)
target_link_libraries(uavinspect-view PRIVATE uavinspect_viewer uavinspect_process uavinspect_warnings)

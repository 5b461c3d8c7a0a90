# The tools: `uavinspect sim|plot|view` (launcher/) and their aliases uavinspect-sim,
# uavinspect-plot, uavinspect-view call the same Command of each (commands.hpp), so each option
# list and each tool's logic exists once.

# Reading a results directory, for the tools that draw one (plot, view). Files only: it needs
# the base's headers (uavinspect::InputError) but links none of the core's libraries.
add_library(uavinspect_run_files STATIC run_files.cpp)
target_include_directories(uavinspect_run_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# (planning: the routing graph's names of the unreachable reasons targets.csv carries)
target_link_libraries(uavinspect_run_files PUBLIC uavinspect_base nlohmann_json::nlohmann_json
                      PRIVATE uavinspect_planning uavinspect_warnings)

# The 3D viewer's library (docs/viewer.md): the page, for a results directory or a live run.
add_subdirectory(viewer)

# The three commands (a library each, so a binary links only what it runs).
add_library(uavinspect_sim_command STATIC sim_command.cpp setup_progress.cpp)
target_include_directories(uavinspect_sim_command PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uavinspect_sim_command PUBLIC uavinspect_process
                      PRIVATE uavinspect_mission uavinspect_warnings)
# Figures from results directories (docs/figures.md).
add_library(uavinspect_plot_command STATIC plot_command.cpp)
target_include_directories(uavinspect_plot_command PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uavinspect_plot_command PUBLIC uavinspect_process
                      PRIVATE uavinspect_run_files uavinspect_warnings)
add_library(uavinspect_view_command STATIC view_command.cpp)
target_include_directories(uavinspect_view_command PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uavinspect_view_command PUBLIC uavinspect_process
                      PRIVATE uavinspect_viewer uavinspect_warnings)

# Inspections re-checked under the camera model (issue 15; docs/results.md).
add_library(uavinspect_camera_check_command STATIC camera_check.cpp camera_check_command.cpp)
target_include_directories(uavinspect_camera_check_command PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uavinspect_camera_check_command PUBLIC uavinspect_process
                      uavinspect_run_files uavinspect_camera PRIVATE uavinspect_warnings)

# The aliases: one main() (alias_main.cpp) compiled once per command.
foreach(tool sim plot view camera_check)
  add_executable(uavinspect-${tool} alias_main.cpp)
  target_compile_definitions(uavinspect-${tool} PRIVATE UAVINSPECT_COMMAND=${tool}_command)
  target_link_libraries(uavinspect-${tool} PRIVATE uavinspect_${tool}_command uavinspect_warnings)
endforeach()
set_target_properties(uavinspect-camera_check PROPERTIES OUTPUT_NAME uavinspect-camera-check)

# The pure core. No DDS include anywhere below this folder. Split into small libraries so that a
# change to one part does not rebuild the CGAL translation units (35-55 s each).

# Geometry and density: Eigen only.
add_library(uavinspect_geometry STATIC
  src/polytope.cpp
  src/voronoi.cpp
  src/density.cpp
)
target_include_directories(uavinspect_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uavinspect_geometry PUBLIC Eigen3::Eigen PRIVATE uavinspect_warnings)

# Object model. CGAL is confined to the three cgal_*.cpp files; object_model.hpp is CGAL-free.
add_library(uavinspect_object STATIC
  src/object_model.cpp
  src/cgal_mesh_io.cpp
  src/cgal_reconstruction.cpp
  src/cgal_surface_distance.cpp
  src/winding_tree.cpp
)
target_include_directories(uavinspect_object PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uavinspect_object PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL uavinspect_warnings)

# Config: yaml-cpp.
add_library(uavinspect_config STATIC
  src/config.cpp
)
target_include_directories(uavinspect_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uavinspect_config PUBLIC Eigen3::Eigen uavinspect_object PRIVATE yaml-cpp uavinspect_warnings)

# Inspection, control, dynamics, the per-agent step and the in-process mission runner.
add_library(uavinspect_core STATIC
  src/inspection.cpp
  src/control.cpp
  src/dynamics.cpp
  src/world.cpp
  src/agent_core.cpp
  src/complete_law.cpp
  src/velocity_filter.cpp
  src/routing.cpp
  src/tour.cpp
  src/mission.cpp
  src/results.cpp
  src/quadrotor.cpp
)
target_include_directories(uavinspect_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uavinspect_core
  PUBLIC uavinspect_geometry uavinspect_object uavinspect_config
  PRIVATE nlohmann_json::nlohmann_json uavinspect_warnings)

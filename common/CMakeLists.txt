# The pure core: one folder and one library per component, each with its own
# include/uavinspect/<component>/ and linking only the components below it, so that an include
# of a component above fails to compile (and tests/architecture checks the order by text too).
# No DDS include anywhere below this folder. CGAL only in object/src/cgal_*.cpp.
# The order, lowest first (docs/architecture.md):
#   base < geometry < density < object < camera < config < paper < planning < scenario < agent
#        < transport < recorder < agent_node, world_core < mission

# uavinspect_component(NAME [SOURCES ...] [DEPS ...] [PRIVATE_DEPS ...])
# Defines uavinspect_NAME from common/NAME/src/SOURCES with common/NAME/include as its public
# include folder; DEPS are public (their headers appear in this component's), PRIVATE_DEPS not.
function(uavinspect_component name)
  cmake_parse_arguments(C "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target uavinspect_${name})
  if(C_SOURCES)
    list(TRANSFORM C_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src/)
    add_library(${target} STATIC ${C_SOURCES})
    target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${name}/include)
    target_link_libraries(${target} PUBLIC ${C_DEPS} PRIVATE ${C_PRIVATE_DEPS} uavinspect_warnings)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/${name}/include)
    target_link_libraries(${target} INTERFACE ${C_DEPS})
  endif()
endfunction()

# Vec3, InputError, the law and inspection-rule enums.
uavinspect_component(base DEPS Eigen3::Eigen)
# Box, convex polytopes and their clipping, Voronoi cells (eq. (8)).
uavinspect_component(geometry SOURCES polytope.cpp voronoi.cpp DEPS uavinspect_base)
# The density (12) and the cell integrals (11).
uavinspect_component(density SOURCES density.cpp density_analytic.cpp density_cubature.cpp
  DEPS uavinspect_geometry)
# The object model: meshes, point clouds, targets, surface distance (with the winding-number
# tree of winding_tree.cpp). CGAL stays in the three cgal_*.cpp files behind the CGAL-free
# object_model.hpp.
uavinspect_component(object
  SOURCES object_model.cpp cgal_mesh_io.cpp cgal_reconstruction.cpp cgal_surface_distance.cpp
          winding_tree.cpp orientation.cpp
  DEPS uavinspect_geometry PRIVATE_DEPS CGAL::CGAL)
# What a camera would see (issue 15): range band, incidence, field of view, line of sight.
uavinspect_component(camera SOURCES camera.cpp DEPS uavinspect_object)
# The scenario schema: strict YAML in, YAML out.
uavinspect_component(config SOURCES config.cpp config_writer.cpp text.cpp
  DEPS uavinspect_geometry uavinspect_camera PRIVATE_DEPS yaml-cpp)
# The paper's pieces: inspection (13), the paper laws (15), (18)-(20), dynamics (1)-(6).
uavinspect_component(paper SOURCES inspection.cpp control.cpp dynamics.cpp quadrotor.cpp
  DEPS uavinspect_base)
# The goal-seeking laws: routing graph, tours, the velocity safety filter, the complete law.
uavinspect_component(planning
  SOURCES routing.cpp routing_search.cpp tour.cpp tour_sparse.cpp tour_sparse_costs.cpp tour_sparse_giant.cpp
          velocity_filter.cpp goal_policy.cpp complete_law.cpp complete_law_constraints.cpp
  DEPS uavinspect_paper uavinspect_config uavinspect_object)
# A scenario built from a config: the object, targets, projections, starts, routing graph.
uavinspect_component(scenario SOURCES scenario.cpp load_object.cpp start_positions.cpp
  camera_rule.cpp
  DEPS uavinspect_planning)
# The per-agent step of Algorithm 1 and its messages.
uavinspect_component(agent SOURCES agent_core.cpp
  DEPS uavinspect_scenario uavinspect_density)
# The transport seam: what agents and the world send and receive, and the in-memory bus.
uavinspect_component(transport SOURCES memory_bus.cpp fault_model.cpp sequence.cpp send_queue.cpp
  DEPS uavinspect_agent Threads::Threads)
# Ground truth, safety figures, stop rules and the results files every runner writes.
uavinspect_component(recorder SOURCES recorder.cpp results.cpp partial_results.cpp
  DEPS uavinspect_transport PRIVATE_DEPS nlohmann_json::nlohmann_json)
# The agent process's logic without DDS (the node and its driver over the seam).
uavinspect_component(agent_node SOURCES agent_node.cpp agent_driver.cpp peer_watch.cpp
  plausibility.cpp
  DEPS uavinspect_transport)
# The world simulator's logic without DDS (dynamics, clock bookkeeping, the recorder).
uavinspect_component(world_core SOURCES world_core.cpp hold_watch.cpp DEPS uavinspect_recorder)
# The in-process runner: the world core and the agent drivers over the in-memory bus.
uavinspect_component(mission SOURCES mission.cpp DEPS uavinspect_agent_node uavinspect_world_core)
# What every binary shares: the command line (errors exit 2), the log (spdlog), signals in a
# thread, and run_app(). Outside the core's order: the core never logs and never sees argv.
uavinspect_component(process SOURCES app.cpp command.cpp log.cpp signals.cpp
  DEPS uavinspect_base spdlog::spdlog CLI11::CLI11 Threads::Threads)

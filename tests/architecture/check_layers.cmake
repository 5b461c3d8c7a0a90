cmake_minimum_required(VERSION 3.25)
# Checks the dependency order of docs/architecture.md by text: no file of a component includes a
# header of a component above it, nothing in common/ includes Fast DDS or a process component,
# and CGAL appears only in common/object/src/cgal_*.cpp. The build enforces most of this too (a
# component's include path holds only the components it links), this catches what a
# transitive link would let through. Run: cmake -DROOT=<source dir> -P check_layers.cmake
if(NOT ROOT)
  message(FATAL_ERROR "check_layers: pass -DROOT=<source dir>")
endif()

# Each component and the components it may include (directly; the closure is computed below).
# The common/ components, lowest first:
set(order base geometry density object config paper planning scenario agent transport recorder
  agent_node world_core mission process)
set(allow_base "")
set(allow_geometry base)
set(allow_density geometry)
set(allow_object geometry)
set(allow_config geometry)
set(allow_paper base)
set(allow_planning paper config object)
set(allow_scenario planning)
set(allow_agent scenario density)
set(allow_transport agent)
set(allow_recorder transport)
set(allow_agent_node transport)
set(allow_world_core recorder)
set(allow_mission agent_node world_core)
# The process side: the Fast DDS transport and the process folders (their executables may use
# the transport and everything below it).
set(allow_process base)
set(allow_dds transport scenario process)
set(allow_agent_exe agent_node dds)
set(allow_world_exe world_core dds)
# The launcher's DDS-free core (run options, mission watch, live feed and server, report).
set(allow_launcher_lib recorder process)

# Folder of each component's files.
foreach(c IN LISTS order)
  set(dir_${c} common/${c})
endforeach()
set(dir_dds dds)
set(dir_agent_exe agent)
set(dir_world_exe world_sim)
set(dir_launcher_lib launcher)
# Header folder name (include/uavinspect/<name>/) of each component.
foreach(c IN LISTS order ITEMS dds)
  set(inc_${c} ${c})
endforeach()
set(inc_agent_exe agent_exe)
set(inc_world_exe world_exe)
set(inc_launcher_lib launcher)
set(components ${order} dds agent_exe world_exe launcher_lib)
# The launcher's binary (src/main.cpp, supervisor, launch, observer, live_view, console) may use
# the DDS transport as well.
set(exe_launcher_lib dds)

# Transitive closure of allow_*.
foreach(c IN LISTS components)
  set(closure ${c})
  set(frontier ${allow_${c}})
  while(frontier)
    list(POP_FRONT frontier d)
    if(NOT d IN_LIST closure)
      list(APPEND closure ${d})
      list(APPEND frontier ${allow_${d}})
    endif()
  endwhile()
  set(closure_${c} ${closure})
endforeach()
# Header folder -> component.
foreach(c IN LISTS components)
  set(comp_of_${inc_${c}} ${c})
endforeach()

set(errors "")
foreach(c IN LISTS components)
  file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/${dir_${c}}/*.hpp ${ROOT}/${dir_${c}}/*.cpp)
  foreach(f IN LISTS files)
    file(STRINGS ${ROOT}/${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    # Files in a process folder's src/ other than the node library belong to its executable.
    set(allowed ${closure_${c}})
    if(DEFINED exe_${c} AND f MATCHES "/src/(dds_|main|supervisor|launch|observer|live_view|console)")
      list(APPEND allowed ${exe_${c}} ${closure_dds})
    endif()
    foreach(line IN LISTS lines)
      if(line MATCHES "[<\"]uavinspect/([a-z_]+)/")
        set(folder ${CMAKE_MATCH_1})
        if(DEFINED comp_of_${folder})
          set(target ${comp_of_${folder}})
          if(NOT target IN_LIST allowed)
            list(JOIN allowed ", " allowed_text)
            list(APPEND errors "${f}: includes a header of '${target}', which '${c}' may not use (allowed: ${allowed_text})")
          endif()
        endif()
      endif()
      if(dir_${c} MATCHES "^common/" AND line MATCHES "[<\"](fastdds|fastrtps|fastcdr)/")
        list(APPEND errors "${f}: includes Fast DDS (common/ is the pure core)")
      endif()
      if(line MATCHES "[<\"]CGAL/" AND NOT f MATCHES "^common/object/src/cgal_[a-z_]+\\.cpp$")
        list(APPEND errors "${f}: includes CGAL (only common/object/src/cgal_*.cpp may)")
      endif()
    endforeach()
  endforeach()
endforeach()

if(errors)
  list(LENGTH errors n)
  list(JOIN errors "\n  " text)
  message(FATAL_ERROR "check_layers: ${n} forbidden include(s):\n  ${text}")
endif()
message(STATUS "check_layers: every include follows the order of docs/architecture.md")

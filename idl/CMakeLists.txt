# idl: the topics of the distributed runtime as a contract (docs/topics.md), and nothing else.
# fastddsgen runs at build time; its output goes to ONE static library, uavinspect_msgs. The
# Fast DDS transport built on it is dds/.

find_program(FASTDDSGEN fastddsgen REQUIRED)

set(UAVINSPECT_IDL ${CMAKE_CURRENT_SOURCE_DIR}/uavinspect_msgs.idl)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(GEN_SOURCES
  ${GEN_DIR}/uavinspect_msgs.cxx
  ${GEN_DIR}/uavinspect_msgsPubSubTypes.cxx
  ${GEN_DIR}/uavinspect_msgsTypeObject.cxx)
set(GEN_HEADERS
  ${GEN_DIR}/uavinspect_msgs.h
  ${GEN_DIR}/uavinspect_msgsPubSubTypes.h
  ${GEN_DIR}/uavinspect_msgsTypeObject.h)
file(MAKE_DIRECTORY ${GEN_DIR})
# fastddsgen needs the -d folder to exist; -replace overwrites the previous output;
# -typeobject generates the type objects that content-filtered topics need.
add_custom_command(
  OUTPUT ${GEN_SOURCES} ${GEN_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND ${FASTDDSGEN} -typeobject -replace -d ${GEN_DIR} ${UAVINSPECT_IDL}
  # Every generated constructor re-registers all type objects; once per process is enough.
  COMMAND ${CMAKE_COMMAND} -DFILE=${GEN_DIR}/uavinspect_msgsTypeObject.cxx
          -P ${CMAKE_CURRENT_SOURCE_DIR}/register_once.cmake
  DEPENDS ${UAVINSPECT_IDL} ${CMAKE_CURRENT_SOURCE_DIR}/register_once.cmake
  COMMENT "fastddsgen uavinspect_msgs.idl"
  VERBATIM)

add_library(uavinspect_msgs STATIC ${GEN_SOURCES})
# Generated code: included as a system directory and compiled without the project's warning flags.
target_include_directories(uavinspect_msgs SYSTEM PUBLIC ${GEN_DIR})
target_link_libraries(uavinspect_msgs PUBLIC fastrtps fastcdr)
set_target_properties(uavinspect_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

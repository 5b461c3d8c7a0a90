# cmake -DFILE=.../uavinspect_msgsTypeObject.cxx -P register_once.cmake
#
# fastddsgen 2.3 (Debian 12) makes every generated type's default constructor call
# registeruavinspect_msgsTypes(), which adds all of the IDL's type objects to Fast DDS's
# TypeObjectFactory again: about 30 lookups in maps keyed by type name, 7.5 us per constructed
# sample on this machine, in every take loop and every write (docs/performance.md, "Type objects
# registered at every construction"). The registration only needs to happen once per process: this
# step makes the generated function do its work under a std::once_flag. It fails the build when
# the generated code no longer has the expected shape, so a new fastddsgen is noticed.
if(NOT DEFINED FILE)
  message(FATAL_ERROR "register_once.cmake: FILE is not set")
endif()
file(READ "${FILE}" text)
set(head "void registeruavinspect_msgsTypes()\n{")
string(FIND "${text}" "${head}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${FILE}: expected the line 'void registeruavinspect_msgsTypes()' "
                      "followed by '{' (fastddsgen's output changed; see idl/register_once.cmake)")
endif()
string(FIND "${text}" "registeruavinspect_msgsTypes_unguarded" again)
if(NOT again EQUAL -1)
  return()  # already done
endif()
set(guarded [=[static void registeruavinspect_msgsTypes_unguarded();

// Patched by idl/register_once.cmake: register the type objects once per process.
void registeruavinspect_msgsTypes()
{
    static std::once_flag once;
    std::call_once(once, registeruavinspect_msgsTypes_unguarded);
}

static void registeruavinspect_msgsTypes_unguarded()
{]=])
string(REPLACE "${head}" "${guarded}" text "${text}")
string(REPLACE "#include <utility>\n" "#include <mutex>\n#include <utility>\n" text "${text}")
file(WRITE "${FILE}" "${text}")

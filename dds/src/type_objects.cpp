// The generated type objects, registered once per process (content-filtered topics need them).
// Kept in a translation unit of its own: TypeObject.h brings Fast DDS's ReturnCode_t comparison
// templates into scope, which make Eigen's enum comparisons ambiguous under C++20.
#include <mutex>

#include "uavinspect_msgsTypeObject.h"

namespace uavinspect::runtime {

void register_type_objects() {
  static std::once_flag once;
  std::call_once(once, [] { registeruavinspect_msgsTypes(); });
}

}  // namespace uavinspect::runtime

// A deliberately wrong include for Architecture.WrongIncludeIsCaught: geometry is below planning.
#include "uavinspect/planning/routing.hpp"

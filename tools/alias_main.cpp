// main() of the alias binaries uavinspect-sim, uavinspect-plot and uavinspect-view: each runs one
// tool's Command alone (tools/commands.hpp), the same code as `uavinspect sim|plot|view`. CMake
// compiles this file once per alias with UAVINSPECT_COMMAND set to the command's function.
#include "commands.hpp"

int main(int argc, char** argv) {
  return uavinspect::process::run_alone(uavinspect::tools::UAVINSPECT_COMMAND(), argc, argv);
}

// `derail sweep` and `derail sweep-merge` (docs/sweeps.md): the command line
// over core/sweep.
#pragma once

#include <string>

namespace derail_app {

// argv[1] is "sweep" or "sweep-merge". Returns the exit code; throws the
// errors main() maps to exit codes (ScenarioError, OutputError: 2).
int sweep_main(int argc, char** argv, const std::string& usage);

}  // namespace derail_app

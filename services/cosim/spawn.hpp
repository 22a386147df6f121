#pragma once
// Starting the processes `cosim run` and `cosim sweep` supervise.
#include <sys/types.h>

#include <string>
#include <vector>

namespace cosim {

/// Starts `words` (a program, looked up in PATH, and its arguments) as a child that dies
/// with this process (PR_SET_PDEATHSIG), so that a killed launcher leaves nothing behind.
/// With `log`, the child's stdout and stderr go to that file (created anew). The child
/// exits 127 if the program cannot be run, 126 if the log cannot be created.
pid_t spawn(const std::vector<std::string>& words, const std::string& log = "");

}  // namespace cosim

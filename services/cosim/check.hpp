#pragma once
// `cosim check`: loads scenarios as `cosim run` would (every check, every FMU's model
// description) without starting anything, and prints each one's system: its components
// with their kind, period and who plays them, every port with its unit, what feeds each
// input and what reads each output.
#include <ostream>
#include <string>
#include <vector>

#include "cosim/scenario.hpp"

namespace cosim {

/// The system of one loaded scenario, as text.
void describe_system(const Scenario& scenario, std::ostream& out);

/// Loads and describes each scenario; a bad one is one line on stderr and exit code 2.
int check_scenarios(const std::vector<std::string>& paths);

}  // namespace cosim

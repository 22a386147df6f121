#pragma once
// The results table: a run's summary beside the scenario's reference values (the paper's).
#include <string>

#include "cosim/scenario.hpp"
#include "cosim/summary.hpp"

namespace cosim {

/// Plain-text table of every vehicle's results, with the reference and the difference.
std::string results_table(const Scenario& scenario, const RunSummary& summary);

}  // namespace cosim

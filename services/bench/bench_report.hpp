#pragma once
// The benchmark's results: the targets each figure is held against, and the Markdown page
// (the same table is printed on stdout).
#include <nlohmann/json.hpp>
#include <string>

namespace cosim::bench {

using Json = nlohmann::ordered_json;

/// The `targets` list computed from the figures in `results` (README "Performance"):
/// name, value, unit, relation, target, ratio (value / target) and met, for each target
/// whose figure was measured.
Json targets(const Json& results);

/// The Markdown page: machine, the figures with their targets, the per-size tables, memory.
std::string markdown(const Json& results);

}  // namespace cosim::bench

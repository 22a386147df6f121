#pragma once
// `cosim sweep`: many runs of one base scenario, each with other values of some of its
// parameters (a grid, or seeded random samples from ranges), N at a time, each a full
// `cosim run` of its own; one table of every run's figures (docs/sweeps.md).
#include <cstdint>
#include <string>
#include <vector>

#include "cosim/fit.hpp"

namespace cosim {

/// A sweep file, read and checked, and the runs it makes.
struct SweepPlan {
  std::string file;       ///< the sweep file
  std::string name;       ///< `sweep:` (default: the file's stem)
  std::string base_path;  ///< the base scenario, absolute
  std::string base_text;
  std::string method;              ///< "grid" or "random"
  std::vector<std::string> paths;  ///< the varied parameters, as the sweep file names them
  std::vector<ScenarioNumber> numbers;
  std::vector<std::vector<double>> runs;  ///< each run's values, in `paths` order
  std::uint64_t seed = 0;                 ///< random
};

/// Reads a sweep file and checks it and every run's scenario as `cosim run` would:
/// ScenarioError (one line naming the sweep file and key, or the run and its values).
SweepPlan read_sweep(const std::string& path);

/// Run `index`'s scenario text: the base with its values, and `paths_relative_to` the
/// base's folder.
std::string sweep_run_text(const SweepPlan& plan, std::size_t index);

/// A run's values of the unit interval from a seed: the k-th draw of a 64-bit Mersenne
/// twister seeded with `seed`, its top 53 bits over 2^53 (the same on every platform).
std::vector<double> unit_draws(std::uint64_t seed, std::size_t count);

struct SweepOptions {
  std::string sweep_path;
  std::string out_dir;
  int jobs = 0;  ///< 0: the number of cores
  std::string mode = "distributed";
  /// Distributed: the first DDS domain; runs at once use it and the next ones (-1: from the
  /// process id, as `cosim run`).
  int domain = -1;
  bool resume = false;
  std::string shard;                 ///< "K/N": the K-th of N shares (1-based)
  std::vector<std::string> collect;  ///< --collect DIR...: merge these shards' results
  std::string log_level = "warn";    ///< each run's
};

/// Runs (or collects) a sweep; returns the exit code: 0 every run succeeded, 1 some
/// failed, 2 a bad sweep file or command line, 130 interrupted.
int run_sweep(const SweepOptions& options);

/// `cosim plot DIR` of a sweep folder: each figure of sweep.csv that varies against each
/// varied parameter, one line per combination of the others (a grid) or a scatter
/// (random), as PNG with its data and gnuplot script, in `out_dir` ("": DIR/figures).
int plot_sweep(const std::string& dir, const std::string& out_dir);

/// The rows of a sweep folder's sweep.csv as written: header first.
std::vector<std::vector<std::string>> read_sweep_table(const std::string& dir);

}  // namespace cosim

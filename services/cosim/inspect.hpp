#pragma once
// `cosim info`, `cosim export` and `cosim replay`: looking into a recording and putting it
// back on the wire. Each returns a process exit code; a recording that cannot be read is
// one line on stderr and exit code 2.
#include <string>
#include <vector>

#include "cosim/network.hpp"
#include "cosim/security.hpp"

namespace cosim {

/// Prints the scenario, time span, step count and, per topic, type, samples, first/last
/// step and writer.
int print_recording_info(const std::string& db_path);

struct ExportOptions {
  std::string db_path;
  std::string topic;
  std::string format = "csv";  ///< csv or json (JSON lines)
  std::string out_path;        ///< "" or "-": standard output
};

/// Writes one topic table as CSV (header of column names, which carry their units) or as
/// JSON lines. Doubles are written with 17 significant digits, so they read back exactly.
int export_topic(const ExportOptions& options);

struct ReplayOptions {
  std::string db_path;
  std::vector<std::string> topics;  ///< empty: every recorded topic
  int domain_id = 0;
  double realtime_factor = 0.0;     ///< 0: as fast as the readers take them
  double wait_for_readers_s = 5.0;  ///< how long to wait for a reader of each topic
  NetworkConfig network;            ///< transports and discovery (a scenario's `network:`)
  JoinSecurity security;            ///< the DDS-Security identity it joins as (default: none)
};

/// Publishes recorded samples into a live DDS domain, in sim-time order.
int replay_to_domain(const ReplayOptions& options);

}  // namespace cosim

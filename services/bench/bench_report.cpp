#include "bench/bench_report.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace cosim::bench {
namespace {

constexpr double kMiB = 1024.0;  // kB per MiB

bool has(const Json& j, const char* key) { return j.contains(key) && !j.at(key).is_null(); }

Json target(const std::string& name, double value, const std::string& unit,
            const std::string& relation, double limit) {
  const bool met = relation == "<=" ? value <= limit : value >= limit;
  return Json{{"name", name},    {"value", value},         {"unit", unit}, {"relation", relation},
              {"target", limit}, {"ratio", value / limit}, {"met", met}};
}

std::string number(double value, int significant = 4) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", significant, value);
  return text;
}

}  // namespace

/// The flat run's mean step in µs: its stepping wall time over its steps, so the tail counts.
double mean_step_us(const Json& flat) { return 1e6 / flat["steps_per_s"].get<double>(); }

Json targets(const Json& r) {
  // The targets of README "Performance" (the step-cost issue's): ratios within one run where
  // the figure depends on the machine.
  Json out = Json::array();
  if (has(r, "flat_distributed")) {
    const Json& flat = r["flat_distributed"];
    // The median step against the median of the run's round trips (bench_main.cpp).
    if (has(flat, "step_to_round_trip")) {
      out.push_back(target("distributed step / raw round trip (medians)",
                           flat["step_to_round_trip"].get<double>(), "x", "<=", 1.5));
    }
    // The mean step (stepping wall time / steps), so that the tail counts, against the same
    // round trip.
    if (has(flat, "round_trip_us") && flat["steps_per_s"].get<double>() > 0.0) {
      out.push_back(target("distributed mean step / raw round trip",
                           mean_step_us(flat) / flat["round_trip_us"].get<double>(), "x",
                           "<=", 2.0));
    }
    // 12 000 is for 2 vCPUs where a round trip costs about 40 µs.
    out.push_back(target("distributed step rate (flat, 1 ms, recorded)", flat["steps_per_s"],
                         "steps/s", ">=", 12000.0));
    if (has(flat, "steady_cpu_to_round_trip_cpu")) {
      out.push_back(target("recorded step's CPU / raw round trip's CPU (steady state)",
                           flat["steady_cpu_to_round_trip_cpu"].get<double>(), "x", "<=", 1.5));
    }
  }
  if (has(r, "structure")) {
    out.push_back(target("open-structure step rate (camera_cruise, 1 ms, recorded)",
                         r["structure"]["steps_per_s"], "steps/s", ">=", 5000.0));
  }
  if (has(r, "participants") && !r["participants"].empty()) {
    const Json& largest = r["participants"].back();
    out.push_back(target("step time, " + std::to_string(largest["participants"].get<int>()) +
                             " participants (median)",
                         largest["step_median_us"].get<double>() / 1e3, "ms", "<=", 1.0));
  }
  if (has(r, "fleet") && !r["fleet"].empty()) {
    // The target is for the layout meant for fleets (network.samples: batched); per vehicle
    // is reported beside it. Recorded (--fleet-logger), a fleet has a target of its own.
    const Json& largest = r["fleet"].back();
    const bool batched = has(largest, "batched");
    const bool recorded = has(r, "config") && r["config"].value("fleet_logger", false);
    out.push_back(
        target("vehicle-steps/s, " + std::to_string(largest["vehicles"].get<int>()) + " vehicles" +
                   (batched ? ", batched" : "") + (recorded ? ", recorded" : ""),
               batched ? largest["batched"]["vehicle_steps_per_s"] : largest["vehicle_steps_per_s"],
               "vehicle-steps/s", ">=", recorded ? 300000.0 : 1000000.0));
  }
  if (has(r, "logger")) {
    out.push_back(target("recording cost (step rate lost to the logger)",
                         r["logger"]["cost_fraction"], "fraction", "<=", 0.05));
  }
  if (has(r, "startup")) {
    out.push_back(
        target("first step after launch", r["startup"]["to_first_step_s"], "s", "<=", 0.5));
  }
  if (has(r, "memory")) {
    double worst_kb = 0.0;
    std::string worst;
    for (const auto& [process, use] : r["memory"].items()) {
      if (process == "cosim") continue;  // the launcher is not a service
      if (use["peak_kb"].get<double>() > worst_kb) {
        worst_kb = use["peak_kb"].get<double>();
        worst = process;
      }
    }
    if (!worst.empty()) {
      out.push_back(target("peak resident memory of a service (" + worst + ")", worst_kb / kMiB,
                           "MiB", "<=", 30.0));
    }
  }
  return out;
}

std::string markdown(const Json& r) {
  std::ostringstream md;
  const Json& m = r["machine"];
  md << "Machine: " << m["cpu_model"].get<std::string>() << ", " << m["cpus"] << " CPUs, Linux "
     << m["kernel"].get<std::string>() << ", Fast DDS " << m["fast_dds"].get<std::string>() << "; "
     << r["config"]["repeat"] << " repetition(s), medians over them"
     << (r["config"]["quick"].get<bool>() ? "; --quick sizes" : "") << ".\n\n";

  md << "| measurement | figure | target | ratio | |\n|---|---|---|---|---|\n";
  auto row = [&](const std::string& what, const std::string& figure, const Json* t) {
    md << "| " << what << " | " << figure << " | ";
    if (t != nullptr) {
      md << (*t)["relation"].get<std::string>() << " " << number((*t)["target"]) << " "
         << (*t)["unit"].get<std::string>() << " | " << number((*t)["ratio"], 3) << " | "
         << ((*t)["met"].get<bool>() ? "ok" : "**missed**");
    } else {
      md << " | | ";
    }
    md << " |\n";
  };
  const Json& t = r["targets"];
  auto find = [&](const std::string& prefix) -> const Json* {
    for (const Json& x : t)
      if (x["name"].get<std::string>().rfind(prefix, 0) == 0) return &x;
    return nullptr;
  };
  if (has(r, "round_trip")) {
    const Json& rt = r["round_trip"];
    std::string waited;
    if (has(rt, "runs") && !rt["runs"].empty() && has(rt["runs"].front(), "wait_set")) {
      std::vector<double> medians;
      for (const Json& run : rt["runs"]) medians.push_back(run["wait_set"]["median_us"]);
      std::sort(medians.begin(), medians.end());
      waited = "; " + number(medians[medians.size() / 2]) + " µs median with wait sets";
    }
    row("raw Fast DDS round trip (2 processes, step-data QoS, listeners)",
        number(rt["median_us"]) + " µs median, " + number(rt["p99_us"]) + " µs p99, " +
            number(rt["min_us"]) + " µs min" + waited +
            (rt.contains("cpu_us_per_round_trip")
                 ? "; " + number(rt["cpu_us_per_round_trip"]) + " µs of CPU each (both processes)"
                 : std::string()),
        nullptr);
  }
  if (has(r, "round_trip") && has(r["round_trip"], "fan_out_median_us")) {
    const Json& rt = r["round_trip"];
    row("raw fan-out round trip (a flat step's traffic: one write read by two echoes, their "
        "two answers read back; 3 processes, listeners)",
        number(rt["fan_out_median_us"]) + " µs median, " + number(rt["fan_out_mean_us"]) +
            " µs mean, " + number(rt["fan_out_p99_us"]) + " µs p99; " +
            number(rt["fan_out_cpu_us"]) + " µs of CPU each (all three processes)",
        nullptr);
  }
  if (has(r, "flat_distributed")) {
    const Json& f = r["flat_distributed"];
    const Json* ratio = find("distributed step / raw");
    row("flat 1 ms, distributed (5 processes): step",
        number(f["step_median_us"]) + " µs median, " + number(f["step_p99_us"]) + " µs p99" +
            (ratio != nullptr ? "; " + number((*ratio)["value"], 3) +
                                    " × the round trip (median of the run's round trips)"
                              : ""),
        ratio);
    if (const Json* mean = find("distributed mean step")) {
      row("flat 1 ms, distributed: mean step (stepping wall time / steps)",
          number(mean_step_us(f)) + " µs; " + number((*mean)["value"], 3) + " × the round trip",
          mean);
    }
    row("flat 1 ms, distributed: rate", number(f["steps_per_s"]) + " steps/s",
        find("distributed step rate"));
    // A CPU figure of the runs with the logger and without it, and its ratio to the CPU of
    // a raw round trip.
    const Json& nolog = r.value("flat_distributed_no_logger", Json::object());
    const auto cpu_row = [&](const std::string& what, const char* key, const char* ratio_key,
                             const Json* goal) {
      if (!f.contains(key)) return;
      row(what,
          number(f[key]) + " µs with the logger" +
              (nolog.contains(key) ? ", " + number(nolog[key]) + " µs without" : std::string()) +
              (f.contains(ratio_key)
                   ? "; " + number(f[ratio_key], 3) + " × the CPU of a raw round trip (" +
                         number(f["round_trip_cpu_before_us"]) + " µs)"
                   : std::string()),
          goal);
    };
    cpu_row(
        "flat 1 ms, distributed: CPU per step (user + system of every process, start-up "
        "included)",
        "cpu_us_per_step", "cpu_to_round_trip_cpu", nullptr);
    cpu_row(
        "flat 1 ms, distributed: CPU per step in the steady state (a short run's CPU taken "
        "out: start-up, admission, shutdown)",
        "steady_cpu_us_per_step", "steady_cpu_to_round_trip_cpu", find("recorded step's CPU"));
    // What the framework adds to the step's own traffic: the step against the raw fan-out
    // measured just before each run (median with median, mean with mean, CPU with CPU), and
    // that fan-out against the plain round trip.
    if (has(f, "step_to_fan_out")) {
      row("flat 1 ms, distributed, against the raw fan-out just before each run",
          "median step " + number(f["step_to_fan_out"], 3) + " ×, mean step " +
              number(f["mean_step_to_fan_out"], 3) + " ×, steady CPU " +
              number(f["steady_cpu_to_fan_out_cpu"], 3) + " ×; the fan-out itself " +
              number(f["fan_out_to_round_trip"], 3) + " × the round trip, " +
              number(f["fan_out_cpu_to_round_trip_cpu"], 3) + " × its CPU",
          nullptr);
    }
  }
  if (has(r, "structure")) {
    const Json& s = r["structure"];
    row("camera_cruise at 1 ms, distributed, recorded (a camera, a controller and a battery "
        "beside the paper's three, each its own process)",
        number(s["steps_per_s"]) + " steps/s; step " + number(s["step_median_us"]) +
            " µs median, " + number(s["step_p99_us"]) + " µs p99",
        find("open-structure step rate"));
  }
  if (has(r, "fmu")) {
    const Json& f = r["fmu"];
    row("flat 1 ms, distributed, vehicle, motor and terrain as FMUs: step",
        number(f["exported_fmus"]["step_median_us"]) + " µs median against " +
            number(f["builtin"]["step_median_us"]) + " µs builtin (" +
            number(f["exported_fmus"]["steps_per_s"]) + " vs " +
            number(f["builtin"]["steps_per_s"]) + " steps/s); " + number(f["step_ratio"], 3) +
            " × (median of alternating pairs)",
        nullptr);
  }
  if (has(r, "flood")) {
    const Json& f = r["flood"];
    row("flat 1 ms, distributed, logger on, flooded by an outsider's vehicle_kinematics",
        number(f["flooded"]["steps_per_s"]) + " steps/s against " +
            number(f["undisturbed"]["steps_per_s"]) + " undisturbed (" +
            number(f["rate_ratio"], 3) + " ×) while the outsider wrote " +
            number(f["outsider_samples_per_s"]) + " samples/s",
        nullptr);
  }
  if (has(r, "sweep")) {
    const Json& w = r["sweep"];
    row("cosim sweep, 24 runs of the 200 ms flat floor",
        number(w["in_process_runs_per_s"]) + " runs/s in-process on " +
            std::to_string(w["cores"].get<int>()) + " cores (" +
            number(w["in_process_vs_single_times_cores"], 3) +
            " × one run's rate × cores); distributed " + number(w["distributed_runs_per_min_1"]) +
            ", " + number(w["distributed_runs_per_min_2"]) + ", " +
            number(w["distributed_runs_per_min_4"]) + " runs/min at 1, 2, 4 at a time",
        nullptr);
  }
  if (has(r, "flat_in_process")) {
    row("flat 1 ms, in-process: rate", number(r["flat_in_process"]["steps_per_s"]) + " steps/s",
        nullptr);
  }
  for (const char* key : {"participants", "fleet"}) {
    if (!has(r, key) || r[key].empty()) continue;
    const Json& last = r[key].back();
    if (std::string(key) == "participants") {
      row("federation of " + std::to_string(last["participants"].get<int>()) + " processes: step",
          number(last["step_median_us"].get<double>() / 1e3) + " ms median, " +
              number(last["step_p99_us"].get<double>() / 1e3) + " ms p99",
          find("step time,"));
    } else {
      const std::string fleet =
          "fleet of " + std::to_string(last["vehicles"].get<int>()) + " vehicles";
      if (has(last, "batched")) {
        row(fleet + ", batched",
            number(last["batched"]["vehicle_steps_per_s"]) + " vehicle-steps/s",
            find("vehicle-steps/s"));
      }
      row(fleet + ", per vehicle", number(last["vehicle_steps_per_s"]) + " vehicle-steps/s",
          has(last, "batched") ? nullptr : find("vehicle-steps/s"));
    }
  }
  if (has(r, "logger")) {
    const Json& l = r["logger"];
    std::string pairs;
    if (has(l, "cost_fraction_runs")) {
      for (const Json& c : l["cost_fraction_runs"])
        pairs += (pairs.empty() ? "" : ", ") + number(100.0 * c.get<double>(), 3) + " %";
      pairs = "; median of neighbouring pairs " + pairs;
    }
    row("recording cost",
        number(100.0 * l["cost_fraction"].get<double>(), 3) + " % (medians " +
            number(l["steps_per_s_recording"]) + " vs " + number(l["steps_per_s_not_recording"]) +
            " steps/s" + pairs + ")",
        find("recording cost"));
    row("logger into SQLite", number(l["samples_per_s"]) + " samples/s sustained", nullptr);
  }
  if (has(r, "recorder")) {
    const Json& rec = r["recorder"];
    row("recorder into SQLite, in-process, without DDS (" + number(rec["vehicles"]) +
            " vehicles, 4 tables; a logger's bound)",
        number(rec["rows_per_s"]) + " rows/s, " + number(rec["us_per_vehicle_step"]) +
            " µs per vehicle-step",
        nullptr);
  }
  if (has(r, "startup")) {
    row("start-up: `cosim run` to first step", number(r["startup"]["to_first_step_s"]) + " s",
        find("first step"));
    row("start-up: whole 1-step run", number(r["startup"]["one_step_run_s"]) + " s", nullptr);
  }
  if (const Json* mem = find("peak resident")) {
    row("peak resident memory, largest service", number((*mem)["value"]) + " MiB", mem);
  }

  if (has(r, "participants")) {
    md << "\nStep time against participants (hub + spokes, one process each):\n\n"
          "| processes | steps | steps/s | step median [µs] | step p99 [µs] |\n"
          "|---|---|---|---|---|\n";
    for (const Json& p : r["participants"]) {
      md << "| " << p["participants"] << " | " << p["steps"] << " | " << number(p["steps_per_s"])
         << " | " << number(p["step_median_us"]) << " | " << number(p["step_p99_us"]) << " |\n";
    }
  }
  if (has(r, "fleet")) {
    md << "\nStep time against fleet size (flat 1 ms, distributed, logger "
       << (r["config"]["fleet_logger"].get<bool>() ? "on" : "off") << "):\n\n"
       << "| vehicles | steps | per vehicle: vehicle-steps/s | step median [µs] | step p99 [µs] "
          "| batched: vehicle-steps/s | step median [µs] | step p99 [µs] | in-process "
          "vehicle-steps/s |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    for (const Json& f : r["fleet"]) {
      md << "| " << f["vehicles"] << " | " << f["steps"] << " | "
         << number(f["vehicle_steps_per_s"]) << " | " << number(f["step_median_us"]) << " | "
         << number(f["step_p99_us"]) << " | ";
      if (has(f, "batched")) {
        const Json& b = f["batched"];
        md << number(b["vehicle_steps_per_s"]) << " | " << number(b["step_median_us"]) << " | "
           << number(b["step_p99_us"]) << " | ";
      } else {
        md << "- | - | - | ";
      }
      md << number(f["in_process_vehicle_steps_per_s"]) << " |\n";
    }
  }
  if (has(r, "memory")) {
    md << "\nResident memory during the distributed flat runs:\n\n"
          "| process | peak VmHWM [MiB] | steady VmRSS [MiB] |\n|---|---|---|\n";
    for (const auto& [process, use] : r["memory"].items()) {
      md << "| " << process << (process == "cosim" ? " (launcher)" : "") << " | "
         << number(use["peak_kb"].get<double>() / kMiB, 3) << " | "
         << number(use["steady_kb"].get<double>() / kMiB, 3) << " |\n";
    }
  }
  if (has(r, "errors") && !r["errors"].empty()) {
    md << "\nErrors:\n\n";
    for (const Json& e : r["errors"]) md << "- " << e.get<std::string>() << "\n";
  }
  return md.str();
}

}  // namespace cosim::bench

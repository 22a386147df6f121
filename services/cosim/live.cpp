#include "cosim/live.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "cosim/dds.hpp"
#include "cosim/discovery.hpp"
#include "cosim/host.hpp"
#include "cosim/scenario_error.hpp"

namespace cosim {

namespace {

using Clock = std::chrono::steady_clock;
using ordered_json = nlohmann::ordered_json;
constexpr auto kWaitSlice = std::chrono::milliseconds(50);

/// Runs `body`; bad input is one line and exit code 2, a DDS failure one line and 1.
int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return kExitFailed;
  }
}

/// Refuses a watch duration that is negative, not a number or beyond a lifetime.
void check_seconds(const char* command, double seconds) {
  if (!(seconds >= 0.0) || seconds > 1e9) {
    throw std::invalid_argument(std::string(command) + ": --seconds must be >= 0");
  }
}

/// The end of a watch: `seconds` from now, or never for 0; also ends on SIGINT/SIGTERM.
class Deadline {
 public:
  explicit Deadline(double seconds)
      : unlimited_(seconds == 0.0),
        end_(Clock::now() +
             std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds))) {}
  bool over() const { return interrupt_requested() || (!unlimited_ && Clock::now() >= end_); }
  /// How long the next wait may block: one slice, or less near the end.
  std::chrono::milliseconds slice() const {
    if (unlimited_) return kWaitSlice;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end_ - Clock::now());
    return std::clamp(left, std::chrono::milliseconds(1), std::chrono::milliseconds(kWaitSlice));
  }

 private:
  bool unlimited_;
  Clock::time_point end_;
};

/// A non-negative `value / unit` (unit a power of ten) written exactly, without trailing
/// zeros: decimal(1'250'000'000, 1'000'000'000) is "1.25".
std::string decimal(long long value, long long unit) {
  std::string fraction = std::to_string(unit + value % unit).substr(1);  // zero-padded
  fraction.erase(fraction.find_last_not_of('0') + 1);
  return std::to_string(value / unit) + (fraction.empty() ? "" : "." + fraction);
}

/// Prints rows as left-aligned columns two spaces apart (the last column unpadded).
void print_columns(std::ostream& out, const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> widths;
  for (const auto& row : rows) {
    widths.resize(std::max(widths.size(), row.size()));
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(widths[c] - row[c].size() + 2, ' ');
    }
    out << line.substr(0, line.find_last_not_of(' ') + 1) << "\n";
  }
}

/// The partitions a command that looks into `run_id` (every run: "") subscribes to.
std::vector<std::string> partitions_to_watch(const std::string& run_id) {
  return run_id.empty() ? every_partition() : run_partitions(run_id, false);
}

// ---- cosim topics -------------------------------------------------------------------------

/// A participant as printed: its name, or its GUID prefix when it gave none.
std::string display_name(const std::string& name, const std::string& guid_prefix) {
  return name.empty() ? "<" + guid_prefix + ">" : name;
}

struct TopicRow {
  std::set<std::string> types;
  int writers = 0, readers = 0;
  std::set<std::string> writer_names, reader_names;
};

/// The run an endpoint belongs to, as printed: its partitions ("-": DDS's default one, where
/// runs started with --default-partition and participants unaware of partitions meet).
std::string run_cell(const EndpointSeen& e) {
  return e.partitions.empty() ? "-" : join(e.partitions, ",");
}

/// Rows by topic, then run: a topic that several runs use has a row for each.
std::map<std::pair<std::string, std::string>, TopicRow> topic_rows(
    const std::vector<EndpointSeen>& endpoints) {
  std::map<std::pair<std::string, std::string>, TopicRow> rows;
  for (const EndpointSeen& e : endpoints) {
    TopicRow& row = rows[{e.topic, run_cell(e)}];
    row.types.insert(e.type_name);
    const std::string who = display_name(e.participant_name, e.participant_guid_prefix);
    const bool writer = e.kind == EndpointSeen::Kind::writer;
    ++(writer ? row.writers : row.readers);
    (writer ? row.writer_names : row.reader_names).insert(who);
  }
  return rows;
}

/// "2 (logger, vehicle)", or "0".
std::string endpoint_cell(int count, const std::set<std::string>& names) {
  if (count == 0) return "0";
  return std::to_string(count) + " (" + join({names.begin(), names.end()}, ", ") + ")";
}

void print_topics(std::ostream& out, int domain, const std::vector<ParticipantSeen>& participants,
                  const std::vector<EndpointSeen>& endpoints) {
  std::vector<std::string> names;
  for (const auto& p : participants) names.push_back(display_name(p.name, p.guid_prefix));
  const auto rows = topic_rows(endpoints);
  out << "domain " << domain << ": " << participants.size() << " participant(s)"
      << (names.empty() ? "" : " (" + join(names, ", ") + ")") << ", " << rows.size()
      << " topic(s)\n";
  if (rows.empty()) return;
  std::vector<std::vector<std::string>> table{{"topic", "type", "writers", "readers", "run"}};
  for (const auto& [key, row] : rows) {
    table.push_back({key.first, join({row.types.begin(), row.types.end()}, " | "),
                     endpoint_cell(row.writers, row.writer_names),
                     endpoint_cell(row.readers, row.reader_names), key.second});
  }
  out << "\n";
  print_columns(out, table);
}

// ---- cosim participants -------------------------------------------------------------------

/// The latest status of each (run, name, writing participant).
using StatusKey = std::tuple<std::string, std::string, std::string>;
using StatusTable = std::map<StatusKey, ParticipantStatus>;

std::string state_text(std::int32_t state) {
  const std::string_view text = to_string(static_cast<ParticipantState>(state));
  return text == "unknown" ? "state " + std::to_string(state) : std::string(text);
}

std::vector<std::string> status_cells(const ParticipantStatus& s) {
  const std::string topic = s.waiting_topic().to_string();
  const std::string waiting = topic.empty() ? "-" : topic + "@" + std::to_string(s.waiting_step());
  return {s.run_id().to_string(),
          s.name().to_string(),
          s.role().to_string(),
          state_text(s.state()),
          s.period_ns() > 0 ? decimal(s.period_ns(), 1'000'000) : "-",
          s.last_step() >= 0 ? std::to_string(s.last_step()) : "-",
          s.last_sim_time_ns() >= 0 ? decimal(s.last_sim_time_ns(), kNanosPerSecond) : "-",
          waiting,
          s.message().to_string()};
}

void print_participants(std::ostream& out, int domain, const StatusTable& statuses) {
  if (statuses.empty()) {
    out << "domain " << domain << ": no participant status\n";
    return;
  }
  std::vector<std::vector<std::string>> table{{"run", "name", "role", "state", "period_ms",
                                               "last_step", "sim_time_s", "waiting_for",
                                               "message"}};
  for (const auto& entry : statuses) table.push_back(status_cells(entry.second));
  print_columns(out, table);
}

// ---- cosim echo ---------------------------------------------------------------------------

/// A step sample as one JSON object: the recording's columns, header first, in IDL order.
template <class T>
ordered_json sample_json(const T& sample) {
  struct Put {
    ordered_json& j;
    void operator()(const char* column, std::int64_t v) { j[column] = v; }
    void operator()(const char* column, std::string_view v) { j[column] = std::string(v); }
    void operator()(const char* column, double v) { j[column] = v; }
  };
  ordered_json j = ordered_json::object();
  visit_sample(sample, Put{j});
  return j;
}

/// Every IDL field in order; the state as text (its number when it has no name).
ordered_json sample_json(const ParticipantStatus& s) {
  const std::string_view state = to_string(static_cast<ParticipantState>(s.state()));
  ordered_json j = ordered_json::object();
  j["run_id"] = s.run_id().to_string();
  j["name"] = s.name().to_string();
  j["role"] = s.role().to_string();
  j["state"] = state == "unknown" ? ordered_json(s.state()) : ordered_json(std::string(state));
  j["period_ns"] = s.period_ns();
  j["last_step"] = s.last_step();
  j["last_sim_time_ns"] = s.last_sim_time_ns();
  j["waiting_topic"] = s.waiting_topic().to_string();
  j["waiting_step"] = s.waiting_step();
  j["message"] = s.message().to_string();
  return j;
}

/// Every IDL field in order; the command as text (its number when it has no name).
ordered_json sample_json(const RunControl& c) {
  static const std::map<std::int32_t, std::string> names{
      {static_cast<std::int32_t>(RunCommand::start), "start"},
      {static_cast<std::int32_t>(RunCommand::stop), "stop"},
      {static_cast<std::int32_t>(RunCommand::abort), "abort"}};
  const auto name = names.find(c.command());
  ordered_json j = ordered_json::object();
  j["run_id"] = c.run_id().to_string();
  j["command"] = name == names.end() ? ordered_json(c.command()) : ordered_json(name->second);
  j["final_time_ns"] = c.final_time_ns();
  j["reason"] = c.reason().to_string();
  j["admitted"] = c.admitted().to_string();
  return j;
}

/// Prints samples of T (each item of a batch) from `topic` until `count` are printed or
/// `seconds` have passed.
/// sample_json of whatever echo_samples takes (a sample, or each item of a batch).
struct SampleJson {
  template <class S>
  ordered_json operator()(const S& s) const {
    return sample_json(s);
  }
};

template <class T, class Json = SampleJson>
int echo_samples(DdsParticipant& dds, QosKind kind, const std::string& topic, long long count,
                 double seconds, Json to_json = {}) {
  auto reader = dds.reader<T>(kind, topic);
  WaitSet waitset;
  waitset.attach(*reader);
  const Deadline deadline(seconds);
  long long printed = 0;
  const auto enough = [&] { return count > 0 && printed >= count; };
  while (!enough() && !deadline.over()) {
    waitset.wait(deadline.slice());
    reader->take_items([&](const auto& sample, const SampleOrigin&) {
      if (enough()) return;
      std::cout << to_json(sample).dump() << "\n" << std::flush;
      ++printed;
    });
  }
  return kExitOk;
}

/// A component's SignalSample as one JSON object: the header, then each value under its
/// output's name (the recording's columns).
ordered_json signal_json(const SignalSample& s, const std::vector<std::string>& names) {
  ordered_json j = ordered_json::object();
  j["step"] = static_cast<std::int64_t>(s.step());
  j["sim_time_ns"] = static_cast<std::int64_t>(s.sim_time_ns());
  j["vehicle_id"] = s.vehicle_id().to_string();
  if (s.values().size() != names.size()) {
    j["values"] = s.values();  // not what the scenario says this topic carries
    return j;
  }
  for (std::size_t i = 0; i < names.size(); ++i) j[names[i]] = s.values()[i];
  return j;
}

/// Echoes a step topic of T, or its batched topic (`<topic>_batch`), item by item.
template <class T>
bool echo_step_topic(const std::string& topic, DdsParticipant& dds, long long count, double seconds,
                     int& code) {
  using Batch = typename TopicTraits<T>::Batch;
  if (topic == TopicTraits<T>::topic) {
    code = echo_samples<T>(dds, step_kind<T>, topic, count, seconds);
    return true;
  }
  if (topic == TopicTraits<T>::batch_topic) {
    code = echo_samples<Batch>(dds, step_kind<Batch>, topic, count, seconds);
    return true;
  }
  return false;
}

/// Echoes `topic` as step samples of the IDL type `type_name` (batches of them when
/// `batched`): a typed topic under a name of the scenario's (a second motor's state).
int echo_typed_topic(const std::string& type_name, bool batched, const std::string& topic,
                     DdsParticipant& dds, long long count, double seconds) {
  int code = kExitFailed;
  const auto echo = [&](auto sample) {
    using T = decltype(sample);
    using Batch = typename TopicTraits<T>::Batch;
    code = batched ? echo_samples<Batch>(dds, step_kind<Batch>, topic, count, seconds)
                   : echo_samples<T>(dds, step_kind<T>, topic, count, seconds);
  };
  if (with_step_type(type_name, echo)) return code;
  throw std::invalid_argument("echo: topic '" + topic + "' has the unknown type " + type_name);
}

int echo_known_topic(const std::string& topic, DdsParticipant& dds, long long count,
                     double seconds) {
  int code = kExitOk;
  if (echo_step_topic<VehicleKinematics>(topic, dds, count, seconds, code) ||
      echo_step_topic<MotorState>(topic, dds, count, seconds, code) ||
      echo_step_topic<TerrainState>(topic, dds, count, seconds, code) ||
      echo_step_topic<VehicleState>(topic, dds, count, seconds, code)) {
    return code;
  }
  if (topic == kParticipantStatusTopic) {
    return echo_samples<ParticipantStatus>(dds, QosKind::status, topic, count, seconds);
  }
  return echo_samples<RunControl>(dds, QosKind::status, topic, count, seconds);
}

}  // namespace

const std::vector<std::string>& echo_topics() {
  static const std::vector<std::string> topics{TopicTraits<VehicleKinematics>::topic,
                                               TopicTraits<MotorState>::topic,
                                               TopicTraits<TerrainState>::topic,
                                               TopicTraits<VehicleState>::topic,
                                               TopicTraits<VehicleKinematics>::batch_topic,
                                               TopicTraits<MotorState>::batch_topic,
                                               TopicTraits<TerrainState>::batch_topic,
                                               TopicTraits<VehicleState>::batch_topic,
                                               kParticipantStatusTopic,
                                               kRunControlTopic};
  return topics;
}

int list_topics(int domain, double seconds, const std::string& run_id, const NetworkConfig& network,
                const JoinSecurity& security) {
  return guarded([&] {
    check_seconds("topics", seconds);
    const DomainObserver observer(domain, "cosim-topics", network, security);
    const Deadline deadline(seconds);
    while (!deadline.over()) observer.wait_for_change(deadline.slice());
    std::vector<EndpointSeen> endpoints = observer.endpoints();
    std::vector<ParticipantSeen> participants = observer.participants();
    if (!run_id.empty()) {
      // That run's endpoints, and the participants that have one.
      endpoints.erase(std::remove_if(endpoints.begin(), endpoints.end(),
                                     [&](const EndpointSeen& e) {
                                       return std::find(e.partitions.begin(), e.partitions.end(),
                                                        run_id) == e.partitions.end();
                                     }),
                      endpoints.end());
      std::set<std::string> in_run;
      for (const EndpointSeen& e : endpoints) in_run.insert(e.participant_guid_prefix);
      participants.erase(std::remove_if(participants.begin(), participants.end(),
                                        [&](const ParticipantSeen& p) {
                                          return in_run.count(p.guid_prefix) == 0;
                                        }),
                         participants.end());
    }
    print_topics(std::cout, domain, participants, endpoints);
    return kExitOk;
  });
}

int list_participants(int domain, double seconds, const std::string& run_id,
                      const NetworkConfig& network, const JoinSecurity& security) {
  return guarded([&] {
    check_seconds("participants", seconds);
    DdsParticipant dds(domain, "cosim-participants", network, security,
                       partitions_to_watch(run_id));
    const DiscoveryNudge nudge(domain, "cosim-participants/nudge", network);  // see discovery.hpp
    auto reader = dds.reader<ParticipantStatus>(QosKind::status, kParticipantStatusTopic);
    WaitSet waitset;
    waitset.attach(*reader);
    const Deadline deadline(seconds);
    StatusTable statuses;
    while (!deadline.over()) {
      waitset.wait(deadline.slice());
      reader->take_all([&](const ParticipantStatus& s, const SampleOrigin& origin) {
        if (!run_id.empty() && s.run_id().to_string() != run_id) return;
        statuses[StatusKey{s.run_id().to_string(), s.name().to_string(), origin.participant()}] = s;
      });
    }
    print_participants(std::cout, domain, statuses);
    return kExitOk;
  });
}

int echo_topic(const std::string& topic, int domain, const std::string& run_id, long long count,
               double seconds, const NetworkConfig& network, const Scenario* scenario,
               const JoinSecurity& security) {
  return guarded([&] {
    // A component of a registered kind: its topic and its outputs' names from the scenario.
    std::vector<std::string> signal_names;
    bool is_signal = false;
    std::string typed_type;  // an IDL type's topic the scenario names (a second motor's)
    bool typed_batch = false;
    if (scenario != nullptr) {
      for (const TopicPlan& plan : scenario->structure.topics()) {
        if (plan.topic == topic && plan.type_name.empty()) {
          is_signal = true;
          signal_names = plan.outputs;
        }
        if (!plan.type_name.empty() &&
            (plan.topic == topic || batch_topic_name(plan.topic) == topic)) {
          typed_type = plan.type_name;
          typed_batch = plan.topic != topic;
        }
      }
    }
    const auto& known = echo_topics();
    const bool is_known = std::find(known.begin(), known.end(), topic) != known.end();
    if (!is_signal && typed_type.empty() && !is_known) {
      throw std::invalid_argument(
          "echo: unknown topic '" + topic + "' (known: " + join(known, ", ") +
          (scenario == nullptr ? "; a component's NAME_state with --scenario FILE)"
                               : "; and the components' topics of " + scenario->file + ")"));
    }
    if (count < 0) throw std::invalid_argument("echo: --count must be >= 0");
    check_seconds("echo", seconds);
    DdsParticipant dds(domain, "cosim-echo", network, security, partitions_to_watch(run_id));
    const DiscoveryNudge nudge(domain, "cosim-echo/nudge", network);  // see discovery.hpp
    if (is_signal) {
      return echo_samples<SignalSample>(
          dds, QosKind::step_data, topic, count, seconds,
          [&](const SignalSample& s) { return signal_json(s, signal_names); });
    }
    if (!is_known) return echo_typed_topic(typed_type, typed_batch, topic, dds, count, seconds);
    return echo_known_topic(topic, dds, count, seconds);
  });
}

}  // namespace cosim

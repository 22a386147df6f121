// The scenario loader: YAML text -> Scenario, with every rule of docs/scenario.md checked.
//
// Layout: a small reading layer (Value: one YAML node with its dotted path and line;
// Section: one YAML map with its allowed keys), then one reader per file section, then
// the cross checks that need several sections. Every error is a ScenarioError naming the
// file, the dotted key and, where yaml-cpp knows it, the line.
#include "cosim/scenario.hpp"

#include <arpa/inet.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include "cosim/components.hpp"
#include "cosim/parameters.hpp"

namespace cosim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxNs = 9.0e18;  ///< durations must fit SimTimeNs with room to spare

int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& problem,
                       int line) {
  fail_scenario(file, key, problem, line);
}

std::string show(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

/// "a list", "a map", "a scalar" or "nothing", for "expected X, got Y".
std::string kind_of(const YAML::Node& node) {
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return node.IsScalar() ? "a scalar" : "nothing";
}

std::vector<std::string> concat(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> out;
  for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
  return out;
}

/// The numbers a key accepts: an interval, each end open or closed (infinite = unbounded).
struct Range {
  double lo = -kInf;
  bool lo_closed = true;
  double hi = kInf;
  bool hi_closed = true;

  bool contains(double v) const {
    return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  }
  std::string describe() const {
    if (lo == -kInf && hi == kInf) return "finite";
    if (hi == kInf) return (lo_closed ? ">= " : "> ") + show(lo);
    if (lo == -kInf) return (hi_closed ? "<= " : "< ") + show(hi);
    return std::string("in ") + (lo_closed ? "[" : "(") + show(lo) + ", " + show(hi) +
           (hi_closed ? "]" : ")");
  }
};

const Range kAnyFinite{};
const Range kPositive{0.0, false};
const Range kNonNegative{0.0, true};

/// One YAML value with the dotted path and line used in error messages.
class Value {
 public:
  Value(const std::string& file, const YAML::Node& node, std::string path, int line)
      : file_(&file), node_(node), path_(std::move(path)), line_(line) {}

  const std::string& file() const { return *file_; }
  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  int line() const { return line_; }

  [[noreturn]] void fail(const std::string& problem) const {
    cosim::fail(*file_, path_, problem, line_);
  }

  /// The scalar's text; lists, maps and empty values are errors.
  std::string scalar(const std::string& expected) const {
    if (node_.IsNull()) fail("missing value (expected " + expected + ")");
    if (!node_.IsScalar()) fail("expected " + expected + ", got " + kind_of(node_));
    return node_.Scalar();
  }

  std::string text() const { return scalar("a string"); }

  double number(const Range& range) const {
    const std::string raw = scalar("a number");
    if (is_string_tagged()) fail("expected a number, got the string \"" + raw + "\"");
    double value = 0.0;
    try {
      value = node_.as<double>();
    } catch (const YAML::Exception&) {
      fail("expected a number, got " + ticked(raw));
    }
    if (!std::isfinite(value)) fail("must be a finite number, got " + ticked(raw));
    if (!range.contains(value)) fail("must be " + range.describe() + ", got " + raw);
    return value;
  }

  /// A number in units of `ns_per_unit` nanoseconds, as a whole number of nanoseconds.
  SimTimeNs nanoseconds(double ns_per_unit, const Range& range) const {
    const double ns = number(range) * ns_per_unit;
    if (std::abs(ns) > kMaxNs) fail("is too large (the limit is " + show(kMaxNs / 1e9) + " s)");
    const double whole = std::round(ns);
    if (std::abs(ns - whole) > 1e-6 + 1e-15 * std::abs(ns))
      fail("must be a whole number of nanoseconds, got " + show(ns) + " ns");
    return static_cast<SimTimeNs>(whole);
  }

  /// YAML 1.2 booleans only: true, True, TRUE, false, False, FALSE (not yes/no/on/off).
  bool flag() const {
    const std::string raw = scalar("true or false");
    if (is_string_tagged()) fail("expected true or false, got the string \"" + raw + "\"");
    if (raw == "true" || raw == "True" || raw == "TRUE") return true;
    if (raw == "false" || raw == "False" || raw == "FALSE") return false;
    fail("expected true or false, got " + ticked(raw));
  }

  /// 1..max_length characters of [A-Za-z0-9_-].
  std::string identifier(std::size_t max_length) const {
    std::string id = text();
    const bool chars_ok = std::all_of(id.begin(), id.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
             c == '_' || c == '-';
    });
    if (id.empty() || id.size() > max_length || !chars_ok)
      fail("must be 1 to " + std::to_string(max_length) + " characters of A-Z a-z 0-9 _ -, got " +
           ticked(id));
    return id;
  }

  template <typename E>
  E choice(const std::vector<std::pair<std::string, E>>& options) const {
    const std::string raw = text();
    std::vector<std::string> names;
    for (const auto& option : options) {
      if (raw == option.first) return option.second;
      names.push_back(option.first);
    }
    fail("must be one of " + join(names) + ", got " + ticked(raw) + did_you_mean(raw, names));
  }

 private:
  bool is_string_tagged() const {
    return node_.Tag() == "!" || node_.Tag() == "tag:yaml.org,2002:str";
  }

  const std::string* file_;
  YAML::Node node_;
  std::string path_;
  int line_;
};

/// The known keys of a map that takes any key (its reader checks them).
const std::vector<std::string> kAnyKey{"*"};

/// One YAML map with its allowed keys. Unknown and duplicate keys are rejected when it is
/// built; values are then read by key, with a default for absent keys.
class Section {
 public:
  /// `map` must be a map; an empty value (`motor:` with nothing after it) counts as empty.
  Section(const Value& map, std::vector<std::string> known)
      : file_(&map.file()), path_(map.path()), line_(map.line()), known_(std::move(known)) {
    if (map.node().IsNull()) return;
    if (!map.node().IsMap()) map.fail("expected a map, got " + kind_of(map.node()));
    for (const auto& item : map.node()) add(item.first, item.second);
  }

  /// Dotted path of `key` ("motor.period_ms"; just the key in the root map).
  std::string path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  int line() const { return line_; }
  const std::string& file() const { return *file_; }
  bool has(const std::string& key) const { return find(key) != nullptr; }

  /// Every key given, in file order.
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& entry : entries_) out.push_back(entry.first);
    return out;
  }

  /// Those of `keys` that are present, in file order.
  std::vector<std::string> present(const std::vector<std::string>& keys) const {
    std::vector<std::string> out;
    for (const auto& entry : entries_)
      if (std::find(keys.begin(), keys.end(), entry.first) != keys.end())
        out.push_back(entry.first);
    return out;
  }

  /// The value of a key that is present.
  const Value& get(const std::string& key) const {
    const Value* value = find(key);
    if (value == nullptr)
      throw std::logic_error("scenario loader: " + path(key) + " read but absent");
    return *value;
  }

  /// An error about `key` (the section itself if empty), on the key's line if present.
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    const Value* value = key.empty() ? nullptr : find(key);
    const std::string where = key.empty() ? (path_.empty() ? "-" : path_) : path(key);
    cosim::fail(*file_, where, problem, value ? value->line() : line_);
  }

  std::string text(const std::string& key, const std::string& fallback) const {
    return has(key) ? get(key).text() : fallback;
  }
  double number(const std::string& key, double fallback, const Range& range) const {
    return has(key) ? get(key).number(range) : fallback;
  }
  bool flag(const std::string& key, bool fallback) const {
    return has(key) ? get(key).flag() : fallback;
  }
  /// A duration given in seconds.
  SimTimeNs seconds(const std::string& key, SimTimeNs fallback, const Range& range) const {
    return has(key) ? get(key).nanoseconds(1e9, range) : fallback;
  }
  template <typename E>
  E choice(const std::string& key, E fallback,
           const std::vector<std::pair<std::string, E>>& options) const {
    return has(key) ? get(key).choice(options) : fallback;
  }

  /// A nested map; an absent one reads as empty (all defaults).
  Section child(const std::string& key, std::vector<std::string> known) const {
    if (has(key)) return Section(get(key), std::move(known));
    return Section(Value(*file_, YAML::Node(), path(key), line_), std::move(known));
  }

  /// The items of a present key that must be a non-empty list.
  std::vector<Value> items(const std::string& key) const {
    const Value& list = get(key);
    if (!list.node().IsSequence())
      list.fail("expected a non-empty list, got " + kind_of(list.node()));
    if (list.node().size() == 0) list.fail("must not be empty");
    std::vector<Value> out;
    for (std::size_t i = 0; i < list.node().size(); ++i) {
      const YAML::Node item = list.node()[i];
      out.emplace_back(*file_, item, list.path() + "[" + std::to_string(i) + "]", line_of(item));
    }
    return out;
  }

 private:
  void add(const YAML::Node& key, const YAML::Node& value) {
    const int key_line = line_of(key);
    if (!key.IsScalar())
      cosim::fail(*file_, path_.empty() ? "-" : path_, "keys must be plain strings", key_line);
    const std::string& name = key.Scalar();
    if (known_ != kAnyKey && std::find(known_.begin(), known_.end(), name) == known_.end())
      cosim::fail(*file_, path(name), "unknown key" + unknown_hint(name), key_line);
    if (const Value* first = find(name))
      cosim::fail(*file_, path(name),
                  "duplicate key (first given on line " + std::to_string(first->line()) + ")",
                  key_line);
    entries_.emplace_back(name, Value(*file_, value, path(name), key_line));
  }

  std::string unknown_hint(const std::string& name) const {
    const std::string hint = did_you_mean(name, known_);
    return hint.empty() ? " (known keys: " + join(known_) + ")" : hint;
  }

  const Value* find(const std::string& key) const {
    for (const auto& entry : entries_)
      if (entry.first == key) return &entry.second;
    return nullptr;
  }

  const std::string* file_;
  std::string path_;
  int line_;
  std::vector<std::string> known_;
  std::vector<std::pair<std::string, Value>> entries_;  ///< in file order; line = the key's line
};

// ---------------------------------------------------------------------------------------
// Keys of each section.

/// Ours, after `scenario`, `description`, `vehicles` and the sections of the kinds and of
/// the role form (top_keys()).
const std::vector<std::string> kTopKeys{
    "logger",      "drive",   "end",          "analysis", "timeouts",
    "reference",   "faults",  "network",      "hosts",    "orchestrator",
    "security",    "components", "connections", "paths_relative_to"};
const std::vector<std::string> kFaultKeys{"bad_sample"};
const std::vector<std::string> kSecurityKeys{"dir"};
// Published values that the results table puts beside ours (keys of the table's rows).
const std::vector<std::string> kReferenceKeys{"source",
                                              "top_speed_mps",
                                              "distance_acceleration_m",
                                              "distance_cruising_m",
                                              "distance_powered_m",
                                              "distance_deceleration_m",
                                              "distance_total_m",
                                              "deceleration_time_s",
                                              "deceleration_time_paper_convention_s",
                                              "tractive_force_n",
                                              "rolling_resistance_n",
                                              "grade_resistance_n"};
const std::vector<std::string> kIdentityKeys{"implementation", "name", "host"};
const std::vector<std::string> kNetworkKeys{"transport",           "discovery", "discovery_server",
                                            "discovery_server_id", "peers",     "interfaces",
                                            "heartbeat_ms",        "samples"};
const std::vector<std::string> kHostKeys{"launch"};
const std::vector<std::string> kOrchestratorKeys{"host"};
const std::vector<std::pair<std::string, double>> kPeriodUnits{
    {"period_ns", 1.0}, {"period_us", 1e3}, {"period_ms", 1e6}, {"period_s", 1e9}};
const std::vector<std::string> kPeriodKeys{"period_ns", "period_us", "period_ms", "period_s"};

const std::vector<std::string> kLoggerKeys =
    concat({kIdentityKeys, {"enabled", "commit_interval_s"}});
const std::vector<std::string> kDriveKeys{"power_on_s", "cutoff_s", "supply_voltage_v"};
const std::vector<std::string> kVehicleEntryKeys{"id", "mass_kg", "initial_position_m",
                                                 "initial_velocity_mps", "drive"};
const std::vector<std::string> kEndKeys{"max_time_s", "stop_when_at_rest", "max_steps"};
const std::vector<std::string> kAnalysisKeys{"cruise_speed_fraction"};
const std::vector<std::string> kTimeoutKeys{"step_s", "join_s", "liveliness_s"};


/// Nanoseconds per unit of a period key.
double ns_per_unit(const std::string& period_key) {
  for (const auto& unit : kPeriodUnits)
    if (unit.first == period_key) return unit.second;
  throw std::logic_error("scenario loader: no unit for " + period_key);
}

// ---------------------------------------------------------------------------------------
// Section readers.

/// Where a value came from, for cross checks that report it later.
struct Where {
  std::string key;     ///< dotted path
  int line = 0;        ///< 0: unknown
  bool given = false;  ///< false: the default
};

/// A participant as the cross checks need it.
struct Participant {
  std::string name;
  Where name_at;
  SimTimeNs period_ns = 0;  ///< 0: the role has no period (logger)
  Where period_at;
};

Where where(const Section& s, const std::string& key) {
  return s.has(key) ? Where{s.path(key), s.get(key).line(), true}
                    : Where{s.path(key), s.line(), false};
}

/// Which roles may be played how.
struct RoleAbilities {
  bool replay = false;    ///< from a recording (motor, terrain)
  bool external = false;  ///< by a process started elsewhere, or by `exec:` (stepped roles)
};

Implementation read_implementation(const Section& s, RoleAbilities can) {
  std::vector<std::pair<std::string, Implementation>> options{{"builtin", Implementation::builtin}};
  if (can.replay) options.emplace_back("replay", Implementation::replay);
  if (can.external) {
    options.emplace_back("external", Implementation::external);
    options.emplace_back("exec", Implementation::exec);
  }
  const Implementation fallback = s.has("replay") ? Implementation::replay
                                  : s.has("exec") ? Implementation::exec
                                                  : Implementation::builtin;
  const Implementation chosen = s.choice<Implementation>("implementation", fallback, options);
  if (s.has("implementation") && chosen != fallback && fallback != Implementation::builtin)
    s.fail("implementation", "contradicts " + ticked(s.path(s.has("replay") ? "replay" : "exec")));
  return chosen;
}

/// The folder a scenario's relative paths are relative to while it is read: its
/// `paths_relative_to`, else its own folder (set by read_scenario for its thread).
thread_local std::filesystem::path tls_relative_base;

/// `given` as a path: absolute, or relative to the scenario's base folder.
std::filesystem::path resolve_path(const std::filesystem::path& given) {
  return given.is_absolute() ? given : tls_relative_base / given;
}

/// implementation, name, replay and exec, common to every participant.
Participant read_identity(const Section& s, ParticipantConfig& config, RoleAbilities can = {}) {
  config.implementation = read_implementation(s, can);
  if (config.implementation == Implementation::replay) {
    if (!s.has("replay"))
      s.fail("implementation", "`replay` needs " + ticked(s.path("replay")) + ": PATH");
    const std::filesystem::path given = s.get("replay").text();
    const std::filesystem::path resolved = resolve_path(given);
    std::error_code error;
    if (!std::filesystem::is_regular_file(resolved, error))
      s.fail("replay", "no such recording: " + resolved.string() +
                           (error ? " (" + error.message() + ")" : ""));
    config.replay_path = resolved.string();
  }
  if (config.implementation == Implementation::exec) {
    if (!s.has("exec"))
      s.fail("implementation", "`exec` needs " + ticked(s.path("exec")) + ": COMMAND");
    config.exec_command = s.get("exec").text();
    if (config.exec_command.find_first_not_of(" \t") == std::string::npos)
      s.fail("exec", "must be a command line");
  }
  if (s.has("name")) config.name = s.get("name").identifier(63);
  Participant who;
  who.name = config.name;
  who.name_at = where(s, "name");
  return who;
}

/// At most one of period_ns/us/ms/s, a whole number of nanoseconds > 0.
void read_period(const Section& s, SimTimeNs& period_ns, Participant& who) {
  const std::vector<std::string> given = s.present(kPeriodKeys);
  if (given.size() > 1)
    s.fail(given[1], "give only one of " + join(kPeriodKeys) + " (" + ticked(s.path(given[0])) +
                         " is given too)");
  if (!given.empty()) period_ns = s.get(given[0]).nanoseconds(ns_per_unit(given[0]), kPositive);
  who.period_ns = period_ns;
  who.period_at = where(s, given.empty() ? "period_ms" : given[0]);
}

DriveSchedule read_drive(const Section& s) {
  DriveSchedule d;
  d.power_on_ns = s.seconds("power_on_s", d.power_on_ns, kNonNegative);
  d.cutoff_ns = s.seconds("cutoff_s", d.cutoff_ns, kNonNegative);
  d.supply_voltage_v = s.number("supply_voltage_v", d.supply_voltage_v, kPositive);
  if (d.cutoff_ns < d.power_on_ns)
    s.fail(s.has("cutoff_s") ? "cutoff_s" : "power_on_s",
           "cutoff_s (" + show(to_seconds(d.cutoff_ns)) + " s) must not be before power_on_s (" +
               show(to_seconds(d.power_on_ns)) + " s)");
  return d;
}

/// Rejects `keys` that are present, saying why.
void forbid(const Section& s, const std::vector<std::string>& keys, const std::string& why) {
  const std::vector<std::string> given = s.present(keys);
  if (!given.empty()) s.fail(given[0], why);
}

/// A pair or triple of keys that go together: all or none.
void require_all(const Section& s, const std::vector<std::string>& group) {
  const std::vector<std::string> given = s.present(group);
  for (const auto& key : group)
    if (!s.has(key))
      s.fail(key, "missing, but required with " + ticked(s.path(given[0])) + " (give all of " +
                      join(group) + ")");
}

LoggerConfig read_logger(const Section& s, std::vector<Participant>& participants) {
  LoggerConfig l;
  participants.push_back(read_identity(s, l));
  l.enabled = s.flag("enabled", l.enabled);
  l.commit_interval_ns = s.seconds("commit_interval_s", l.commit_interval_ns, kPositive);
  return l;
}

/// `vehicles:`: ids, each alone or as a map {id, mass_kg, initial_position_m,
/// initial_velocity_mps, drive: {power_on_s, cutoff_s, supply_voltage_v}}.
std::vector<std::string> read_vehicle_ids(const Section& top,
                                          std::vector<VehicleOverride>& overrides) {
  std::vector<std::string> ids;
  bool any_override = false;
  for (const Value& item : top.items("vehicles")) {
    VehicleOverride o;
    std::string id;
    if (item.node().IsMap()) {
      const Section v(item, kVehicleEntryKeys);
      if (!v.has("id")) v.fail("id", "missing (the vehicle's id)");
      id = v.get("id").identifier(31);
      if (v.has("mass_kg")) o.mass_kg = v.get("mass_kg").number(kPositive);
      if (v.has("initial_position_m"))
        o.initial_position_m = v.get("initial_position_m").number(kAnyFinite);
      if (v.has("initial_velocity_mps"))
        o.initial_velocity_mps = v.get("initial_velocity_mps").number(kNonNegative);
      const Section d = v.child("drive", kDriveKeys);
      if (d.has("power_on_s")) o.power_on_ns = d.get("power_on_s").nanoseconds(1e9, kNonNegative);
      if (d.has("cutoff_s")) o.cutoff_ns = d.get("cutoff_s").nanoseconds(1e9, kNonNegative);
      if (d.has("supply_voltage_v"))
        o.supply_voltage_v = d.get("supply_voltage_v").number(kPositive);
      any_override = true;
    } else {
      id = item.identifier(31);
    }
    if (std::find(ids.begin(), ids.end(), id) != ids.end())
      item.fail("duplicate vehicle id " + ticked(id));
    ids.push_back(id);
    overrides.push_back(o);
  }
  if (!any_override) overrides.clear();
  return ids;
}

/// Each vehicle's own drive schedule is a schedule: its cut-off not before its power-on.
void check_vehicle_drives(const Scenario& sc, const Section& top) {
  for (std::size_t i = 0; i < sc.vehicle_overrides.size(); ++i) {
    const DriveSchedule d = sc.drive_of(i);
    if (d.cutoff_ns < d.power_on_ns)
      cosim::fail(top.file(), "vehicles[" + std::to_string(i) + "].drive",
                  "cutoff_s (" + show(to_seconds(d.cutoff_ns)) +
                      " s) must not be before power_on_s (" + show(to_seconds(d.power_on_ns)) +
                      " s) for vehicle " + ticked(sc.vehicle_ids[i]),
                  top.get("vehicles").line());
  }
}

std::string read_name(const Section& top) {
  if (!top.has("scenario")) top.fail("scenario", "missing (required: the scenario's name)");
  std::string name = top.get("scenario").text();
  if (name.empty()) top.fail("scenario", "must not be empty");
  return name;
}

/// `security: {dir: PATH}`: the DDS-Security folder, relative to the scenario file. Its
/// files are checked by the launcher, which knows the participants and the domain.
SecurityConfig read_security(const Section& s) {
  SecurityConfig security;
  if (!s.has("dir")) s.fail("dir", "missing (the folder made by deploy/security/make-pki.sh)");
  const std::filesystem::path given = s.get("dir").text();
  if (given.empty()) s.fail("dir", "must not be empty");
  const std::filesystem::path resolved = resolve_path(given);
  std::error_code error;
  if (!std::filesystem::is_directory(resolved, error))
    s.fail("dir", "no such folder: " + resolved.string());
  security.dir = resolved.string();
  return security;
}

// ---------------------------------------------------------------------------------------
// Network and hosts (docs/multi-host.md).

/// A dotted IPv4 address.
std::string ipv4_address(const Value& v) {
  const std::string text = v.text();
  in_addr parsed{};
  if (inet_pton(AF_INET, text.c_str(), &parsed) != 1)
    v.fail("expected an IPv4 address such as 192.168.1.10, got " + ticked(text));
  return text;
}

/// A non-empty list of distinct IPv4 addresses.
std::vector<std::string> read_addresses(const Section& s, const std::string& key) {
  std::vector<std::string> out;
  for (const Value& item : s.items(key)) {
    const std::string address = ipv4_address(item);
    if (std::find(out.begin(), out.end(), address) != out.end())
      item.fail("duplicate address " + ticked(address));
    out.push_back(address);
  }
  return out;
}

/// `discovery_server: "IP:PORT"`.
void read_discovery_server(const Value& v, NetworkConfig& n) {
  const std::string text = v.text();
  const auto colon = text.rfind(':');
  const std::string port = colon == std::string::npos ? "" : text.substr(colon + 1);
  const bool digits =
      !port.empty() && port.size() <= 5 &&
      std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits || std::stoi(port) < 1 || std::stoi(port) > 65535)
    v.fail(
        "expected \"IP:PORT\" (an IPv4 address and a port 1..65535, as given to "
        "fast-discovery-server -l IP -p PORT), got " +
        ticked(text));
  n.discovery_server_address =
      ipv4_address(Value(v.file(), YAML::Node(text.substr(0, colon)), v.path(), v.line()));
  n.discovery_server_port = static_cast<std::uint16_t>(std::stoi(port));
}

NetworkConfig read_network(const Section& s) {
  NetworkConfig n;
  n.transport = s.choice<TransportKind>(
      "transport", n.transport, {{"default", TransportKind::builtin}, {"udp", TransportKind::udp}});
  const DiscoveryKind implied = s.has("discovery_server") ? DiscoveryKind::server
                                : s.has("peers")          ? DiscoveryKind::unicast
                                                          : DiscoveryKind::multicast;
  n.discovery = s.choice<DiscoveryKind>("discovery", implied,
                                        {{"multicast", DiscoveryKind::multicast},
                                         {"server", DiscoveryKind::server},
                                         {"unicast", DiscoveryKind::unicast}});
  const std::string chosen = "(" + ticked(s.path("discovery")) + " is " +
                             (n.discovery == DiscoveryKind::server    ? "server"
                              : n.discovery == DiscoveryKind::unicast ? "unicast"
                                                                      : "multicast") +
                             ")";
  if (n.discovery != DiscoveryKind::server)
    forbid(s, {"discovery_server", "discovery_server_id"},
           "only used with discovery: server " + chosen);
  if (n.discovery != DiscoveryKind::unicast)
    forbid(s, {"peers"}, "only used with discovery: unicast " + chosen);
  if (n.discovery == DiscoveryKind::server && !s.has("discovery_server"))
    s.fail("discovery", "`server` needs " + ticked(s.path("discovery_server")) + ": \"IP:PORT\"");
  if (n.discovery == DiscoveryKind::unicast && !s.has("peers"))
    s.fail("discovery", "`unicast` needs " + ticked(s.path("peers")) + ": [IP, ...]");
  if (s.has("discovery_server")) read_discovery_server(s.get("discovery_server"), n);
  if (s.has("discovery_server_id")) {
    const double id = s.get("discovery_server_id").number(Range{0.0, true, 255.0, true});
    if (id != std::floor(id))
      s.fail("discovery_server_id", "must be a whole number, got " + show(id));
    n.discovery_server_id = static_cast<int>(id);
  }
  n.samples = s.choice<SampleLayout>(
      "samples", n.samples,
      {{"per_vehicle", SampleLayout::per_vehicle}, {"batched", SampleLayout::batched}});
  if (s.has("peers")) n.peers = read_addresses(s, "peers");
  if (s.has("interfaces")) n.interfaces = read_addresses(s, "interfaces");
  return n;
}

/// `hosts:` a map from host name to `{launch: "command prefix"}`.
std::map<std::string, HostConfig> read_hosts(const Section& top) {
  std::map<std::string, HostConfig> hosts;
  if (!top.has("hosts")) return hosts;
  const Value& all = top.get("hosts");
  if (all.node().IsNull()) return hosts;
  if (!all.node().IsMap())
    all.fail("expected a map of host names to {launch: \"command prefix\"}, got " +
             kind_of(all.node()));
  for (const auto& item : all.node()) {
    const Value key(top.file(), item.first, all.path(), line_of(item.first));
    HostConfig host;
    host.name = key.identifier(63);
    const Section entry(
        Value(top.file(), item.second, all.path() + "." + host.name, line_of(item.second)),
        kHostKeys);
    host.launch = entry.text("launch", "");
    hosts[host.name] = host;
  }
  return hosts;
}

/// A role's `host:`: one of `hosts:`, for a process the launcher starts.
std::string read_host(const Section& s, const std::map<std::string, HostConfig>& hosts,
                      Implementation implementation) {
  if (!s.has("host")) return {};
  const Value& v = s.get("host");
  const std::string name = v.text();
  if (implementation == Implementation::external)
    v.fail("not for an external participant (whoever starts it decides where it runs)");
  if (hosts.count(name) == 0) {
    std::vector<std::string> names;
    for (const auto& entry : hosts) names.push_back(entry.first);
    v.fail("no host " + ticked(name) + " in `hosts:`" +
           (names.empty() ? std::string(" (there is no `hosts:` section)")
                          : " (known: " + join(names) + ")" + did_you_mean(name, names)));
  }
  return name;
}

// ---------------------------------------------------------------------------------------
// Cross checks.

[[noreturn]] void fail_at(const std::string& file, const Where& at, const std::string& problem) {
  fail(file, at.key, problem + (at.given ? "" : " (the default)"), at.line);
}

/// Participant names are unique across roles; the one given in the file is blamed.
void check_names(const std::string& file, const std::vector<Participant>& participants) {
  for (std::size_t j = 0; j < participants.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      if (participants[i].name != participants[j].name) continue;
      const bool blame_j = participants[j].name_at.given || !participants[i].name_at.given;
      const Participant& blamed = blame_j ? participants[j] : participants[i];
      const Participant& other = blame_j ? participants[i] : participants[j];
      fail_at(file, blamed.name_at,
              "participant name " + ticked(blamed.name) + " is already used by " +
                  ticked(other.name_at.key));
    }
  }
}

/// `end:`. A run of more base-tick steps than `max_steps` (10^6 unless given) is refused:
/// most often a period or a time in the wrong unit.
EndCondition read_end(const Section& s, SimTimeNs largest_period_ns, SimTimeNs base_tick_ns) {
  EndCondition e;
  e.max_time_ns = s.seconds("max_time_s", e.max_time_ns, kPositive);
  e.stop_when_at_rest = s.flag("stop_when_at_rest", e.stop_when_at_rest);
  if (s.has("max_steps")) {
    const double steps = s.get("max_steps").number(Range{1.0, true, 1e15, true});
    if (steps != std::floor(steps))
      s.fail("max_steps", "must be a whole number, got " + show(steps));
    e.max_steps = static_cast<long long>(steps);
  }
  if (e.max_time_ns < largest_period_ns)
    s.fail("max_time_s", "must be at least the largest period (" +
                             std::to_string(largest_period_ns) + " ns), got " +
                             std::to_string(e.max_time_ns) + " ns");
  const long long steps = base_tick_ns > 0 ? e.max_time_ns / base_tick_ns + 1 : 0;
  if (steps > e.max_steps) {
    const std::string given = s.has("max_time_s") ? "" : " (the default)";
    s.fail("max_time_s", "gives " + std::to_string(steps) + " steps of " +
                             show(to_seconds(base_tick_ns) * 1e3) + " ms (the smallest period)" +
                             given + ", more than end.max_steps (" + std::to_string(e.max_steps) +
                             "): a period or a time in the wrong unit? Raise end.max_steps if "
                             "so many are meant");
  }
  return e;
}

// ---------------------------------------------------------------------------------------
// The components (docs/scenario.md "System structure"), in either form.

const std::vector<std::string> kComponentKeys =
    concat({{"kind", "implementation", "host", "exec", "replay", "parameters"}, kPeriodKeys});
const std::vector<std::string> kConnectionKeys{"from", "to"};
/// The old form's shorthand: a top-level section per component of the paper's system,
/// named as its kind and holding both who plays it and its parameters. It reads as
/// `components:` with those three and the connections their participants read.
const std::vector<std::string> kRoleSections{"motor", "vehicle", "terrain"};
/// The structure's order of the role form's components.
const std::vector<std::string> kRoleOrder{"vehicle", "motor", "terrain"};

/// The kinds a component may have, for messages.
std::vector<std::string> known_kinds() { return kind_registry().names(); }

/// The top level's keys: ours, the role form's sections and the sections kinds read.
std::vector<std::string> top_keys() {
  std::vector<std::string> shared;
  for (const std::string& name : kind_registry().names())
    for (const std::string& section : kind_registry().find(name)->scenario_sections)
      if (std::find(shared.begin(), shared.end(), section) == shared.end())
        shared.push_back(section);
  return concat({{"scenario", "description", "vehicles"}, shared, kRoleSections, kTopKeys});
}

/// A component while the scenario is read: its setup may still change (kind.connected).
struct Reading {
  const ComponentKind* kind = nullptr;
  std::shared_ptr<ComponentSetup> setup;
};

/// One component: `id` holds who plays it and its period, `params` its kind's parameters
/// (the same map in the role form, `parameters:` in the components form).
ComponentDecl read_component(const std::string& name, const ComponentKind& kind,
                             const Section& id, const Section& params, const Section& top,
                             Scenario& sc, std::vector<Participant>& participants,
                             std::vector<Reading>& readings) {
  ComponentConfig component;
  component.name = component.component = name;
  component.kind = kind.name;
  Participant who = read_identity(id, component, {kind.replayable, true});
  component.period_ns = kind.default_period_ns;
  read_period(id, component.period_ns, who);
  if (component.period_ns == 0) id.fail("", "missing a period (period_ms, or period_ns/us/s)");
  participants.push_back(who);
  component.host = read_host(id, sc.hosts, component.implementation);
  KindContext context{
      component, sc.drive,
      [&top, &kind](const std::string& section, const std::vector<std::string>& keys) {
        if (std::find(kind.scenario_sections.begin(), kind.scenario_sections.end(), section) ==
            kind.scenario_sections.end())
          throw std::logic_error("kind " + kind.name + " reads `" + section +
                                 "` without declaring it");
        return Parameters(std::make_shared<const Parameters::Impl>(top.child(section, keys)));
      },
      id.file(), tls_relative_base.string()};
  const Parameters own(std::make_shared<const Parameters::Impl>(id));
  if (!kind.component_keys.empty()) context.own = &own;
  auto setup = std::make_shared<ComponentSetup>(
      kind.configure(Parameters(std::make_shared<const Parameters::Impl>(params)), context));
  ComponentDecl decl;
  decl.name = name;
  decl.kind = kind.name;
  decl.participant = component.name;
  decl.implementation = component.implementation;
  decl.host = component.host;
  decl.period_ns = component.period_ns;
  decl.interface = setup->interface;
  decl.period_at = {who.period_at.key, who.period_at.line};
  component.setup = setup;
  sc.components.push_back(std::move(component));
  readings.push_back({&kind, std::move(setup)});
  return decl;
}

/// `components:`, in file order.
void read_components(const Section& top, Scenario& sc, std::vector<Participant>& participants,
                     std::vector<Reading>& readings) {
  const Value& all = top.get("components");
  if (!all.node().IsMap() || all.node().size() == 0)
    all.fail("expected a map of component names to {kind: KIND, ...}, got " +
             (all.node().IsMap() ? std::string("an empty map") : kind_of(all.node())));
  for (const auto& item : all.node()) {
    const Value key(top.file(), item.first, all.path(), line_of(item.first));
    const std::string name = key.identifier(31);
    // Its name starts its topics' names, which are the recording's table names.
    if (!is_column_name(name))
      key.fail(
          "a component's name must start with a letter or _ and hold only A-Z a-z 0-9 _, "
          "got " +
          ticked(name));
    const std::string path = all.path() + "." + name;
    // The kind first: it may declare keys of its own (the fmu kind's `fmu:`).
    const ComponentKind* declared = nullptr;
    if (item.second.IsMap() && item.second["kind"] && item.second["kind"].IsScalar())
      declared = kind_registry().find(item.second["kind"].Scalar());
    const Section c(Value(top.file(), item.second, path, line_of(item.first)),
                    declared ? concat({kComponentKeys, declared->component_keys}) : kComponentKeys);
    if (!c.has("kind")) c.fail("", "missing `kind` (kinds: " + join(known_kinds()) + ")");
    const std::string kind_name = c.get("kind").text();
    const ComponentKind* kind = kind_registry().find(kind_name);
    if (kind == nullptr) {
      const std::vector<std::string> kinds = known_kinds();
      c.fail("kind", "unknown kind " + ticked(kind_name) + " (kinds: " + join(kinds) + ")" +
                         did_you_mean(kind_name, kinds));
    }
    std::size_t instances = 0;
    for (const ComponentConfig& other : sc.components) instances += other.kind == kind_name;
    if (kind->singleton && name != kind_name)
      c.fail("kind", "a component of kind " + ticked(kind_name) + " must be named " +
                         ticked(kind_name) + " (its topics carry that name), got " + ticked(name));
    if (kind->singleton && instances > 0) c.fail("kind", "given twice");
    if (kind->max_instances > 0 && instances >= kind->max_instances)
      c.fail("kind", "more components of kind " + ticked(kind_name) + " than a run takes (at most " +
                         std::to_string(kind->max_instances) + ")");
    ComponentDecl decl =
        read_component(name, *kind, c,
                       c.child("parameters", kind->open_parameters ? kAnyKey : kind->parameter_keys),
                       top, sc, participants, readings);
    decl.at = {path, key.line()};
    const std::vector<std::string> period_keys = c.present(kPeriodKeys);
    decl.period_at = period_keys.empty()
                         ? SourceRef{path, key.line()}
                         : SourceRef{c.path(period_keys[0]), c.get(period_keys[0]).line()};
    sc.structure.components.push_back(std::move(decl));
  }
  // A kind that needs others: each of them is there too (the vehicle's motor and terrain).
  for (const ComponentConfig& c : sc.components) {
    const ComponentKind& kind = *kind_registry().find(c.kind);
    for (const std::string& needed : kind.needs) {
      const bool given = std::any_of(sc.components.begin(), sc.components.end(),
                                     [&](const ComponentConfig& o) { return o.kind == needed; });
      if (!given) {
        const ComponentKind& other = *kind_registry().find(needed);
        all.fail((other.singleton ? "missing the component " + ticked(needed) + " (kind " +
                                        ticked(needed) + ")"
                                  : "missing a component of kind " + ticked(needed)) +
                 ": a component of kind " + ticked(c.kind) + " (" + ticked(c.component) +
                 ") needs one of each of the kinds " + join(kind.needs));
      }
    }
  }
}

/// The role form: the sections motor, vehicle and terrain as components of those kinds
/// (each named as its section), their participants' inputs as the connections.
void read_roles(const Section& top, Scenario& sc, std::vector<Participant>& participants,
                std::vector<Reading>& readings) {
  std::vector<ComponentDecl> decls;
  for (const std::string& role : kRoleSections) {
    const ComponentKind& kind = *kind_registry().find(role);
    std::vector<std::string> keys = concat({kIdentityKeys, kPeriodKeys, kind.parameter_keys});
    if (kind.replayable) keys.push_back("replay");
    keys.push_back("exec");
    const Section s = top.child(role, keys);
    ComponentDecl decl = read_component(role, kind, s, s, top, sc, participants, readings);
    decl.at = {role, top.has(role) ? top.get(role).line() : 0};
    decls.push_back(std::move(decl));
  }
  // In the structure's order, the vehicle first.
  auto order = [](const std::string& kind) {
    return std::find(kRoleOrder.begin(), kRoleOrder.end(), kind) - kRoleOrder.begin();
  };
  std::vector<std::size_t> index(decls.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = i;
  std::sort(index.begin(), index.end(),
            [&](std::size_t a, std::size_t b) { return order(decls[a].kind) < order(decls[b].kind); });
  std::vector<ComponentConfig> components;
  std::vector<Reading> sorted;
  const std::size_t first = readings.size() - decls.size();
  for (std::size_t i : index) {
    sc.structure.components.push_back(decls[i]);
    components.push_back(sc.components[i]);
    sorted.push_back(readings[first + i]);
  }
  sc.components = std::move(components);
  readings.resize(first);
  readings.insert(readings.end(), sorted.begin(), sorted.end());
  for (const ComponentDecl& c : sc.structure.components) {
    const ComponentKind& kind = *kind_registry().find(c.kind);
    if (!kind.fixed_inputs) continue;
    for (const FixedInput& wire : kind.fixed_inputs(sc.structure, c.name)) {
      Connection k;
      parse_port_ref(wire.from, k.from);
      parse_port_ref(c.name + "." + wire.to, k.to);
      k.from.at = k.to.at = {c.name, 0};
      sc.structure.connections.push_back(std::move(k));
    }
  }
}

bool is_wire(const Connection& k, const std::string& component, const FixedInput& wire) {
  return k.from.text() == wire.from && k.to.component == component && k.to.port == wire.to;
}

/// The inputs a kind's participant reads from fixed topics: every such connection is
/// given, and no other reaches those inputs.
void check_fixed_inputs(const SystemStructure& system, const std::string& file,
                        const Value& components) {
  struct Fixed {
    const ComponentDecl* component;
    std::vector<FixedInput> wires;
  };
  std::vector<Fixed> all;
  for (const ComponentDecl& c : system.components) {
    const ComponentKind* kind = kind_registry().find(c.kind);
    if (kind != nullptr && kind->fixed_inputs)
      all.push_back({&c, kind->fixed_inputs(system, c.name)});
  }
  const std::string why = " (a component of kind `";
  for (const Connection& k : system.connections) {
    for (const Fixed& f : all) {
      if (k.to.component != f.component->name) continue;
      std::vector<std::string> sources;
      bool wired = false;
      for (const FixedInput& wire : f.wires) {
        if (wire.to != k.to.port) continue;
        sources.push_back(ticked(wire.from));
        wired = wired || is_wire(k, f.component->name, wire);
      }
      if (sources.empty() || wired) continue;  // an input that takes any output, or the wire
      cosim::fail(file, k.to.at.key,
                  ticked(k.to.text()) + " is read only from " + join(sources) + why +
                      f.component->kind + "` reads it from a fixed topic)",
                  k.to.at.line);
    }
  }
  for (const Fixed& f : all) {
    for (const FixedInput& wire : f.wires) {
      const bool given = std::any_of(
          system.connections.begin(), system.connections.end(),
          [&](const Connection& k) { return is_wire(k, f.component->name, wire); });
      if (!given)
        components.fail("missing the connection {from: " + wire.from + ", to: " +
                        f.component->name + "." + wire.to + "}" + why + f.component->kind +
                        "` reads it from a fixed topic)");
    }
  }
}

/// Each kind sees the connections once they are read (kind.connected).
void connect_components(Scenario& sc, const std::vector<Reading>& readings,
                        const std::string& file) {
  for (std::size_t i = 0; i < sc.components.size(); ++i) {
    const Reading& r = readings[i];
    if (!r.kind->connected) continue;
    r.kind->connected(*r.setup, sc.structure, sc.components[i], file);
    for (ComponentDecl& decl : sc.structure.components)
      if (decl.name == sc.components[i].component) decl.interface = r.setup->interface;
  }
}

/// `from: COMPONENT.PORT` or one item of `to:`.
PortRef read_port_ref(const Value& v) {
  PortRef ref;
  const std::string problem = parse_port_ref(v.text(), ref);
  if (!problem.empty()) v.fail(problem);
  ref.at = {v.path(), v.line()};
  return ref;
}

std::vector<Connection> read_connections(const Section& top) {
  std::vector<Connection> out;
  if (!top.has("connections")) return out;
  for (const Value& item : top.items("connections")) {
    const Section k(item, kConnectionKeys);
    if (!k.has("from")) k.fail("from", "missing (the output: COMPONENT.PORT)");
    if (!k.has("to")) k.fail("to", "missing (the input, or a list of inputs: COMPONENT.PORT)");
    const PortRef from = read_port_ref(k.get("from"));
    const Value& to = k.get("to");
    if (to.node().IsSequence()) {
      if (to.node().size() == 0) to.fail("must not be empty");
      for (std::size_t i = 0; i < to.node().size(); ++i)
        out.push_back({from, read_port_ref(Value(to.file(), to.node()[i],
                                                 to.path() + "[" + std::to_string(i) + "]",
                                                 line_of(to.node()[i])))});
    } else {
      out.push_back({from, read_port_ref(to)});
    }
  }
  return out;
}

/// The well-known ports a participant of `sc` tries on each unicast peer: one per process
/// of the run on a host at most (its components' participants, the orchestrator, the logger
/// and the launcher's own), with room for tools beside them, and never fewer than 16.
std::uint32_t participants_per_host_for(const Scenario& sc) {
  std::set<std::string> names;
  for (const ComponentDecl& c : sc.structure.components) names.insert(c.participant_name());
  const std::size_t run = names.size() + 2 + (sc.logger.enabled ? 1 : 0);
  return static_cast<std::uint32_t>(
      std::max<std::size_t>(kParticipantsPerPeerHost, run + kToolParticipantsBesideARun));
}

Scenario read_scenario(const YAML::Node& root, const std::string& file) {
  const Section top(Value(file, root, "", 0), top_keys());
  // Where relative paths start: the file's folder, or `paths_relative_to` (a scenario
  // written elsewhere, as cosim sweep writes each run's, names its origin's folder).
  const std::filesystem::path own = std::filesystem::path(file).parent_path();
  tls_relative_base = own;
  if (top.has("paths_relative_to")) {
    const std::filesystem::path given = top.get("paths_relative_to").text();
    if (given.empty()) top.fail("paths_relative_to", "must name a folder");
    tls_relative_base = given.is_absolute() ? given : own / given;
    std::error_code error;
    if (!std::filesystem::is_directory(tls_relative_base, error))
      top.fail("paths_relative_to", "no such folder: " + tls_relative_base.string());
  }
  Scenario sc;
  sc.name = read_name(top);
  sc.description = top.text("description", sc.description);
  if (top.has("vehicles")) sc.vehicle_ids = read_vehicle_ids(top, sc.vehicle_overrides);
  sc.drive = read_drive(top.child("drive", kDriveKeys));
  const Section network = top.child("network", kNetworkKeys);
  sc.network = read_network(network);
  sc.hosts = read_hosts(top);
  // Repair in milliseconds wherever a packet can be lost; on one machine nothing is.
  const bool one_machine = sc.network.transport == TransportKind::builtin &&
                           sc.network.discovery == DiscoveryKind::multicast && sc.hosts.empty();
  sc.network.heartbeat_ns =
      network.has("heartbeat_ms")
          ? network.get("heartbeat_ms").nanoseconds(1e6, Range{0.0, false, 1e4, true})
          : (one_machine ? kLocalHeartbeatNs : kNetworkHeartbeatNs);
  sc.network.nack_suppression_ns = one_machine ? sc.network.heartbeat_ns : 0;
  sc.network.one_machine = one_machine;
  // Shared memory sized for the fleet's burst of one step (network.hpp).
  if (sc.network.batched())
    sc.network.shm_segment_bytes = shared_memory_segment_for(sc.vehicle_ids.size());
  else
    sc.network.shm_port_queue_messages = shared_memory_port_queue_for(sc.vehicle_ids.size());
  sc.orchestrator_host =
      read_host(top.child("orchestrator", kOrchestratorKeys), sc.hosts, Implementation::builtin);
  std::vector<Participant> participants;
  std::vector<Reading> readings;
  const bool components_form = top.has("components");
  if (components_form) {
    forbid(top, kRoleSections,
           "give the system either as `components:` and `connections:` or as the sections " +
               join(kRoleSections) + ", not both");
    read_components(top, sc, participants, readings);
  } else {
    forbid(top, {"connections"}, "only used with `components:`");
    read_roles(top, sc, participants, readings);
  }
  const Section logger = top.child("logger", kLoggerKeys);
  sc.logger = read_logger(logger, participants);
  sc.logger.host = read_host(logger, sc.hosts, sc.logger.implementation);
  check_vehicle_drives(sc, top);
  check_names(file, participants);
  if (components_form) sc.structure.connections = read_connections(top);
  connect_components(sc, readings, file);
  check_structure(sc.structure, file);
  if (components_form) check_fixed_inputs(sc.structure, file, top.get("components"));
  // Every stepped participant is a component: check_structure checked their periods
  // against the base tick.
  SimTimeNs largest_period_ns = 0;
  for (const ComponentDecl& c : sc.structure.components)
    largest_period_ns = std::max(largest_period_ns, c.period_ns);
  sc.end = read_end(top.child("end", kEndKeys), largest_period_ns,
                    sc.structure.components.empty() ? 0 : sc.structure.base_tick_ns());
  const Section analysis = top.child("analysis", kAnalysisKeys);
  sc.analysis.cruise_speed_fraction = analysis.number(
      "cruise_speed_fraction", sc.analysis.cruise_speed_fraction, Range{0.0, false, 1.0, false});
  const Section timeouts = top.child("timeouts", kTimeoutKeys);
  sc.step_timeout_ns = timeouts.seconds("step_s", sc.step_timeout_ns, kPositive);
  sc.join_timeout_ns = timeouts.seconds("join_s", sc.join_timeout_ns, kPositive);
  sc.network.lease_ns = timeouts.seconds("liveliness_s", sc.network.lease_ns, kPositive);
  sc.network.lease_given = timeouts.has("liveliness_s");
  sc.faults.abort_on_bad_sample =
      top.child("faults", kFaultKeys)
          .choice<bool>("bad_sample", true, {{"abort", true}, {"ignore", false}});
  if (top.has("security")) sc.security = read_security(top.child("security", kSecurityKeys));
  const Section reference = top.child("reference", kReferenceKeys);
  for (const std::string& key : reference.present(kReferenceKeys)) {
    if (key == "source") {
      sc.reference_source = reference.text(key, "");
    } else {
      sc.reference[key] = reference.number(key, 0.0, Range{-kInf, false, kInf, false});
    }
  }
  sc.network.participants_per_host = participants_per_host_for(sc);
  return sc;
}

/// The one YAML document of the text; syntax errors, no document or several are errors.
/// Counts the documents of a YAML text and where each starts, without building nodes.
class DocumentCounter final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
  std::vector<YAML::Mark> starts;
};

[[noreturn]] void yaml_syntax_error(const std::string& file, const YAML::Mark& mark,
                                    const std::string& message) {
  throw ScenarioError(
      file, "line " + std::to_string(mark.line + 1) + ", column " + std::to_string(mark.column + 1),
      "YAML syntax error: " + message);
}

/// The one YAML document of the text; syntax errors, no document or several are errors.
/// Documents are counted first with an event handler that stops at the second one or when
/// the parser stops advancing: yaml-cpp 0.7's LoadAll never returns on some inputs (e.g.
/// a lone ","; upstream issue 1040, found by tests/fuzz).
YAML::Node parse_document(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentCounter counter;
    while (counter.starts.size() < 2 && parser.HandleNextDocument(counter)) {
      const auto& s = counter.starts;
      if (s.size() == 2 && s[1].pos == s[0].pos) yaml_syntax_error(file, s[1], "unexpected text");
    }
    if (counter.starts.size() > 1) {
      fail(file, "-", "the file holds more than one YAML document, expected one",
           counter.starts[1].line + 1);
    }
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    yaml_syntax_error(file, e.mark, e.msg);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file, "-", std::string("YAML error: ") + e.what());
  }
  if (!root.IsDefined() || root.IsNull())
    throw ScenarioError(file, "-", "the file is empty (expected a map of scenario keys)");
  if (!root.IsMap())
    fail(file, "-", "expected a map of scenario keys, got " + kind_of(root), line_of(root));
  return root;
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& file) {
  Scenario sc = read_scenario(parse_document(text, file), file);
  sc.file = file;
  sc.text = text;
  return sc;
}

Scenario load_scenario(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ScenarioError(path, "-", "cannot open file (it is a directory)");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ScenarioError(path, "-",
                        "cannot open file (" + std::generic_category().message(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(path, "-", "cannot read file");
  return parse_scenario(text.str(), path);
}

// ---------------------------------------------------------------------------------------
// Parameters (cosim/parameters.hpp): a component's `parameters:` over the reading layer.

class Parameters::Impl {
 public:
  explicit Impl(Section parameters) : section(std::move(parameters)) {}
  Section section;
};

namespace {

Range range_of(const NumberRange& r) { return Range{r.lo, !r.lo_open, r.hi, !r.hi_open}; }

}  // namespace

Parameters::Parameters(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

bool Parameters::has(const std::string& key) const { return impl_->section.has(key); }

std::vector<std::string> Parameters::keys() const { return impl_->section.keys(); }

std::vector<std::string> Parameters::present(const std::vector<std::string>& keys) const {
  return impl_->section.present(keys);
}

void Parameters::forbid(const std::vector<std::string>& keys, const std::string& why) const {
  cosim::forbid(impl_->section, keys, why);
}

void Parameters::require_all(const std::vector<std::string>& group) const {
  cosim::require_all(impl_->section, group);
}

bool Parameters::flag(const std::string& key, bool fallback) const {
  return impl_->section.flag(key, fallback);
}

SimTimeNs Parameters::seconds(const std::string& key, SimTimeNs fallback, NumberRange range) const {
  return impl_->section.seconds(key, fallback, range_of(range));
}

Parameters Parameters::child(const std::string& key, const std::vector<std::string>& keys) const {
  return Parameters(std::make_shared<const Impl>(impl_->section.child(key, keys)));
}

std::vector<Parameters> Parameters::maps(const std::string& key,
                                         const std::vector<std::string>& keys) const {
  if (!has(key)) fail(key, "missing (required)");
  std::vector<Parameters> out;
  for (const Value& item : impl_->section.items(key))
    out.emplace_back(std::make_shared<const Impl>(Section(item, keys)));
  return out;
}

double Parameters::number(const std::string& key, double fallback, NumberRange range) const {
  return impl_->section.number(key, fallback, range_of(range));
}

double Parameters::required_number(const std::string& key, NumberRange range) const {
  if (!has(key)) fail(key, "missing (required)");
  return impl_->section.get(key).number(range_of(range));
}

std::vector<double> Parameters::numbers(const std::string& key, std::vector<double> fallback,
                                        NumberRange range) const {
  if (!has(key)) return fallback;
  std::vector<double> out;
  for (const Value& item : impl_->section.items(key)) out.push_back(item.number(range_of(range)));
  return out;
}

unsigned long long Parameters::whole_number(const std::string& key,
                                            unsigned long long fallback) const {
  if (!has(key)) return fallback;
  const Value& v = impl_->section.get(key);
  const std::string raw = v.scalar("a whole number");
  const bool digits =
      !raw.empty() && raw.size() <= 19 &&
      std::all_of(raw.begin(), raw.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits) v.fail("expected a whole number >= 0 (at most 19 digits), got " + ticked(raw));
  return std::stoull(raw);
}

std::string Parameters::text(const std::string& key, const std::string& fallback) const {
  return impl_->section.text(key, fallback);
}

std::string Parameters::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& options) const {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& option : options) pairs.emplace_back(option, option);
  return impl_->section.choice<std::string>(key, fallback, pairs);
}

void Parameters::fail(const std::string& key, const std::string& problem) const {
  impl_->section.fail(key, problem);
}

void Parameters::check(const std::string& problem) const {
  if (problem.empty()) return;
  const auto colon = problem.find(": ");
  if (colon == std::string::npos) fail("", problem);
  fail(problem.substr(0, colon), problem.substr(colon + 2));
}

std::string Parameters::path(const std::string& key) const { return impl_->section.path(key); }

}  // namespace cosim

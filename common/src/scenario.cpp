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
#include <sstream>
#include <system_error>
#include <utility>

#include "cosim/parameters.hpp"
#include "motor/motor_ports.hpp"
#include "terrain/terrain_ports.hpp"
#include "vehicle/vehicle_ports.hpp"

namespace cosim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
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

std::string ticked(const std::string& text) { return "`" + text + "`"; }

/// "a list", "a map", "a scalar" or "nothing", for "expected X, got Y".
std::string kind_of(const YAML::Node& node) {
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return node.IsScalar() ? "a scalar" : "nothing";
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& word : words) out += (out.empty() ? "" : ", ") + word;
  return out;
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
    if (std::find(known_.begin(), known_.end(), name) == known_.end())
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

const std::vector<std::string> kTopKeys{
    "scenario", "description", "vehicles",     "drivetrain", "motor",      "vehicle",    "terrain",
    "logger",   "drive",       "end",          "analysis",   "timeouts",   "reference",  "faults",
    "network",  "hosts",       "orchestrator", "security",   "components", "connections"};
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

const std::vector<std::string> kDrivetrainKeys{"gear_ratio", "efficiency", "wheel_radius_m"};
const std::vector<std::string> kWheelForm{"max_tractive_force_n", "wheel_torque_slope_nm_per_mps"};
const std::vector<std::string> kShaftForm{"stall_torque_nm", "torque_slope_nm_per_radps"};
const std::vector<std::string> kElectricalKeys{
    "armature_resistance_ohm", "torque_constant_nm_per_a", "back_emf_constant_v_per_radps"};
const std::vector<std::string> kMotorKeys =
    concat({kIdentityKeys,
            kPeriodKeys,
            {"model", "armature_inductance_h", "replay", "exec"},
            kWheelForm,
            kShaftForm,
            kElectricalKeys});
const std::vector<std::string> kVehicleKeys =
    concat({kIdentityKeys,
            kPeriodKeys,
            {"mass_kg", "gravity_mps2", "air_density_kgpm3", "frontal_area_m2", "drag_coefficient",
             "integrator", "initial_position_m", "initial_velocity_mps", "exec"}});
const std::vector<std::string> kTerrainKeys =
    concat({kIdentityKeys, kPeriodKeys, {"segments", "replay", "exec"}});
const std::vector<std::string> kSegmentKeys{"start_m", "slope_deg", "slope_rad",
                                            "rolling_coefficient"};
const std::vector<std::string> kLoggerKeys =
    concat({kIdentityKeys, {"enabled", "commit_interval_s"}});
const std::vector<std::string> kDriveKeys{"power_on_s", "cutoff_s", "supply_voltage_v"};
const std::vector<std::string> kVehicleEntryKeys{"id", "mass_kg", "initial_position_m",
                                                 "initial_velocity_mps", "drive"};
const std::vector<std::string> kEndKeys{"max_time_s", "stop_when_at_rest"};
const std::vector<std::string> kAnalysisKeys{"cruise_speed_fraction"};
const std::vector<std::string> kTimeoutKeys{"step_s", "join_s", "liveliness_s"};

constexpr double kDefaultInductanceH = 0.005;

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

/// implementation, name, replay and exec, common to every participant.
Participant read_identity(const Section& s, ParticipantConfig& config, RoleAbilities can = {}) {
  config.implementation = read_implementation(s, can);
  if (config.implementation == Implementation::replay) {
    if (!s.has("replay"))
      s.fail("implementation", "`replay` needs " + ticked(s.path("replay")) + ": PATH");
    const std::filesystem::path given = s.get("replay").text();
    const std::filesystem::path resolved =
        given.is_absolute() ? given : std::filesystem::path(s.file()).parent_path() / given;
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

DrivetrainConfig read_drivetrain(const Section& s) {
  DrivetrainConfig d;
  d.gear_ratio = s.number("gear_ratio", d.gear_ratio, kPositive);
  d.efficiency = s.number("efficiency", d.efficiency, Range{0.0, false, 1.0, true});
  d.wheel_radius_m = s.number("wheel_radius_m", d.wheel_radius_m, kPositive);
  return d;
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

/// The torque-speed line T = T_stall - K * omega, in the wheel or the shaft form.
/// Returns the key of the slope, for errors about it.
std::string read_line(const Section& s, const DrivetrainConfig& d, MotorConfig& m) {
  const std::vector<std::string> given = s.present(concat({kWheelForm, kShaftForm}));
  if (given.empty())
    s.fail("", "missing the torque-speed line: give " + join(kWheelForm) + " (wheel form) or " +
                   join(kShaftForm) + " (shaft form)");
  // The form of the first line key in the file is the one meant; keys of the other are extra.
  const bool is_wheel =
      std::find(kWheelForm.begin(), kWheelForm.end(), given[0]) != kWheelForm.end();
  const std::vector<std::string>& form = is_wheel ? kWheelForm : kShaftForm;
  forbid(s, is_wheel ? kShaftForm : kWheelForm,
         "cannot be mixed with " + ticked(s.path(given[0])) + ": give either the wheel form (" +
             join(kWheelForm) + ") or the shaft form (" + join(kShaftForm) + ")");
  require_all(s, form);
  const double stall = s.get(form[0]).number(kPositive);
  const double slope = s.get(form[1]).number(kNonNegative);
  const double reduction = d.efficiency * d.gear_ratio;  // eta * G
  m.stall_torque_nm = is_wheel ? stall * d.wheel_radius_m / reduction : stall;
  m.torque_slope_nm_per_radps =
      is_wheel ? slope * d.wheel_radius_m / (reduction * d.gear_ratio) : slope;
  return form[1];
}

/// Dynamic model: R, k_t, k_e either given (the line is then derived) or derived from the line.
void read_electrical(const Section& s, const DrivetrainConfig& d, MotorConfig& m) {
  const double v = m.rated_voltage_v;
  m.armature_inductance_h = s.number("armature_inductance_h", kDefaultInductanceH, kPositive);
  if (s.present(kElectricalKeys).empty()) {
    const std::string slope_key = read_line(s, d, m);
    if (!(m.torque_slope_nm_per_radps > 0.0))
      s.fail(slope_key,
             "must be > 0 for the dynamic model (k_t = k_e = K*V/T_stall is derived from it)");
    m.torque_constant_nm_per_a = m.torque_slope_nm_per_radps * v / m.stall_torque_nm;
    m.back_emf_constant_v_per_radps = m.torque_constant_nm_per_a;
    m.armature_resistance_ohm = m.torque_constant_nm_per_a * v / m.stall_torque_nm;
    return;
  }
  require_all(s, kElectricalKeys);
  forbid(s, concat({kWheelForm, kShaftForm}),
         "not allowed when " + join(kElectricalKeys) +
             " are given (the torque-speed line is derived from them)");
  m.armature_resistance_ohm = s.get("armature_resistance_ohm").number(kPositive);
  m.torque_constant_nm_per_a = s.get("torque_constant_nm_per_a").number(kPositive);
  m.back_emf_constant_v_per_radps = s.get("back_emf_constant_v_per_radps").number(kPositive);
  m.stall_torque_nm = m.torque_constant_nm_per_a * v / m.armature_resistance_ohm;
  m.torque_slope_nm_per_radps =
      m.torque_constant_nm_per_a * m.back_emf_constant_v_per_radps / m.armature_resistance_ohm;
}

/// `id` holds who plays the role and its period; `s` the model's keys (the same section in
/// the role form, `parameters:` in the components form).
MotorConfig read_motor(const Section& id, const Section& s, const DrivetrainConfig& d,
                       double supply_voltage_v, std::vector<Participant>& participants,
                       const std::string& component = "motor") {
  MotorConfig m;
  m.name = m.component = component;  // the participant's name unless `name:` says otherwise
  Participant who = read_identity(id, m, {true, true});
  read_period(id, m.period_ns, who);
  participants.push_back(who);
  m.rated_voltage_v = supply_voltage_v;
  m.model = s.choice<MotorModelKind>(
      "model", m.model,
      {{"quasi_static", MotorModelKind::quasi_static}, {"dynamic", MotorModelKind::dynamic}});
  if (m.implementation != Implementation::builtin) {
    return m;  // someone else's model (or a recording) answers for the torque line
  }
  if (m.model == MotorModelKind::dynamic) {
    read_electrical(s, d, m);
  } else {
    forbid(s, concat({{"armature_inductance_h"}, kElectricalKeys}),
           "only used by the dynamic model (`" + s.path("model") + "` is quasi_static)");
    read_line(s, d, m);
  }
  return m;
}

VehicleConfig read_vehicle(const Section& id, const Section& s,
                           std::vector<Participant>& participants) {
  VehicleConfig v;
  Participant who = read_identity(id, v, {false, true});
  read_period(id, v.period_ns, who);
  participants.push_back(who);
  v.mass_kg = s.number("mass_kg", v.mass_kg, kPositive);
  v.gravity_mps2 = s.number("gravity_mps2", v.gravity_mps2, kPositive);
  v.air_density_kgpm3 = s.number("air_density_kgpm3", v.air_density_kgpm3, kNonNegative);
  v.frontal_area_m2 = s.number("frontal_area_m2", v.frontal_area_m2, kNonNegative);
  v.drag_coefficient = s.number("drag_coefficient", v.drag_coefficient, kNonNegative);
  v.integrator = s.choice<Integrator>("integrator", v.integrator,
                                      {{"euler", Integrator::euler}, {"rk4", Integrator::rk4}});
  v.initial_position_m = s.number("initial_position_m", v.initial_position_m, kAnyFinite);
  v.initial_velocity_mps = s.number("initial_velocity_mps", v.initial_velocity_mps, kNonNegative);
  return v;
}

FloorSegment read_segment(const Section& s) {
  FloorSegment seg;
  seg.start_m = s.number("start_m", seg.start_m, kAnyFinite);
  const std::vector<std::string> slope = s.present({"slope_deg", "slope_rad"});
  if (slope.size() > 1) s.fail(slope[1], "give only one of slope_deg, slope_rad");
  if (s.has("slope_deg"))
    seg.slope_rad = s.get("slope_deg").number(Range{-90.0, false, 90.0, false}) * kPi / 180.0;
  if (s.has("slope_rad"))
    seg.slope_rad = s.get("slope_rad").number(Range{-kPi / 2, false, kPi / 2, false});
  seg.rolling_coefficient = s.number("rolling_coefficient", seg.rolling_coefficient, kNonNegative);
  return seg;
}

/// The floor: segments sorted by start_m, the first at 0.
std::vector<FloorSegment> read_segments(const Section& terrain) {
  std::vector<FloorSegment> out;
  for (const Value& item : terrain.items("segments")) {
    const Section s(item, kSegmentKeys);
    out.push_back(read_segment(s));
    if (out.size() == 1 && out[0].start_m != 0.0)
      s.fail("start_m", "the first segment must start at 0, got " + show(out[0].start_m));
    if (out.size() > 1 && !(out.back().start_m > out[out.size() - 2].start_m))
      s.fail("start_m", "must be greater than the previous segment's start_m (" +
                            show(out[out.size() - 2].start_m) + "), got " +
                            show(out.back().start_m));
  }
  return out;
}

TerrainConfig read_terrain(const Section& id, const Section& s,
                           std::vector<Participant>& participants) {
  TerrainConfig t;
  Participant who = read_identity(id, t, {true, true});
  read_period(id, t.period_ns, who);
  participants.push_back(who);
  if (s.has("segments")) t.segments = read_segments(s);
  return t;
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
  const std::filesystem::path resolved =
      given.is_absolute() ? given : std::filesystem::path(s.file()).parent_path() / given;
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

EndCondition read_end(const Section& s, SimTimeNs largest_period_ns) {
  EndCondition e;
  e.max_time_ns = s.seconds("max_time_s", e.max_time_ns, kPositive);
  e.stop_when_at_rest = s.flag("stop_when_at_rest", e.stop_when_at_rest);
  if (e.max_time_ns < largest_period_ns)
    s.fail("max_time_s", "must be at least the largest period (" +
                             std::to_string(largest_period_ns) + " ns), got " +
                             std::to_string(e.max_time_ns) + " ns");
  return e;
}

// ---------------------------------------------------------------------------------------
// The components form (docs/scenario.md "System structure").

const std::vector<std::string> kComponentKeys =
    concat({{"kind", "implementation", "host", "exec", "replay", "parameters"}, kPeriodKeys});
const std::vector<std::string> kConnectionKeys{"from", "to"};
/// The kinds whose participants and IDL types are the paper's.
const std::vector<std::string> kPaperKinds{"vehicle", "motor", "terrain"};

/// A role's keys without those the components form gives at the component's level.
std::vector<std::string> model_keys(const std::vector<std::string>& role_keys) {
  const std::vector<std::string> identity =
      concat({kIdentityKeys, kPeriodKeys, {"replay", "exec"}});
  std::vector<std::string> out;
  for (const auto& key : role_keys) {
    if (std::find(identity.begin(), identity.end(), key) == identity.end()) out.push_back(key);
  }
  return out;
}

/// The paper's wiring, as the paper's participants read their inputs.
struct Wire {
  std::string from;
  std::string to;
};
/// For the motors named `motors` (the role form's one: `motor`): each motor reads the
/// vehicle's shaft speed and its torque line drives the vehicle, whose position gives the
/// floor, whose slope and rolling coefficient act on the vehicle.
std::vector<Wire> paper_wiring(const std::vector<std::string>& motors) {
  std::vector<Wire> wires;
  for (const std::string& m : motors) {
    wires.push_back({"vehicle.shaft_speed_radps", m + ".shaft_speed_radps"});
    if (&m == &motors.front()) wires.push_back({"vehicle.position_m", "terrain.position_m"});
    wires.push_back({m + ".shaft_torque_nm", "vehicle.shaft_torque_nm"});
    wires.push_back(
        {m + ".torque_speed_slope_nm_per_radps", "vehicle.torque_speed_slope_nm_per_radps"});
  }
  wires.push_back({"terrain.slope_rad", "vehicle.slope_rad"});
  wires.push_back({"terrain.rolling_coefficient", "vehicle.rolling_coefficient"});
  return wires;
}

/// The names of the motors in `system`, in file order.
std::vector<std::string> motor_names(const SystemStructure& system) {
  std::vector<std::string> out;
  for (const ComponentDecl& c : system.components)
    if (c.kind == "motor") out.push_back(c.name);
  return out;
}

/// The paper kinds' inputs that any output may feed (the others are read only as the paper
/// wires them): the motor's supply (a battery) and PWM duty cycle (a controller).
bool is_open_input(const SystemStructure& system, const PortRef& to) {
  const ComponentDecl* c = system.find(to.component);
  return c != nullptr && c->kind == "motor" && (to.port == "supply_voltage_v" || to.port == "duty");
}

bool is_wire(const Connection& k, const Wire& wire) {
  return k.from.text() == wire.from && k.to.text() == wire.to;
}

/// The kinds a component may have, for messages.
std::vector<std::string> known_kinds() { return concat({kPaperKinds, kind_registry().names()}); }

/// The role form (sections motor, vehicle, terrain) as a system structure: the paper's
/// system, the vehicle's kinematics to the motor and the terrain, their states back.
SystemStructure role_structure(const Scenario& sc, const Section& top,
                               const std::vector<Participant>& participants) {
  SystemStructure system;
  auto add = [&](const std::string& name, const std::string& kind, const ParticipantConfig& role,
                 SimTimeNs period_ns, ComponentInterface interface) {
    ComponentDecl c;
    c.name = name;
    c.participant = role.name;
    c.kind = kind;
    c.implementation = role.implementation;
    c.period_ns = period_ns;
    c.host = role.host;
    c.interface = std::move(interface);
    c.at = {name, top.has(name) ? top.get(name).line() : 0};
    c.period_at = {name + ".period_ms", c.at.line};
    for (const Participant& p : participants)
      if (p.name == role.name && p.period_ns > 0) c.period_at = {p.period_at.key, p.period_at.line};
    system.components.push_back(std::move(c));
  };
  add("vehicle", "vehicle", sc.vehicle, sc.vehicle.period_ns, vehicle_interface("vehicle"));
  add("motor", "motor", sc.motor, sc.motor.period_ns, motor_interface("motor", sc.motor));
  add("terrain", "terrain", sc.terrain, sc.terrain.period_ns, terrain_interface("terrain"));
  for (const Wire& wire : paper_wiring({"motor"})) {
    Connection k;
    parse_port_ref(wire.from, k.from);
    parse_port_ref(wire.to, k.to);
    k.from.at = k.to.at = {k.to.component, 0};
    system.connections.push_back(std::move(k));
  }
  return system;
}

/// Every connection into the paper's kinds is the paper's, and each of those is given: their
/// participants read their inputs from the paper's topics.
void check_paper_wiring(const SystemStructure& system, const std::string& file,
                        const Value& components) {
  const std::vector<Wire> wiring = paper_wiring(motor_names(system));
  auto wired = [&wiring](const Connection& k) {
    return std::any_of(wiring.begin(), wiring.end(),
                       [&](const Wire& wire) { return is_wire(k, wire); });
  };
  for (const Connection& k : system.connections) {
    const ComponentDecl* to = system.find(k.to.component);
    if (to == nullptr ||
        std::find(kPaperKinds.begin(), kPaperKinds.end(), to->kind) == kPaperKinds.end() ||
        is_open_input(system, k.to))
      continue;
    if (!wired(k)) {
      std::string allowed;
      for (const Wire& wire : wiring)
        if (k.to.text() == wire.to) allowed = wire.from;
      const std::string what = allowed.empty()
                                   ? " cannot be connected (it keeps its default)"
                                   : " is read only from " + ticked(allowed);
      cosim::fail(file, k.to.at.key,
                  ticked(k.to.text()) + what +
                      " (the paper's vehicle, motor and terrain are wired as in the paper; "
                      "inputs of the other kinds take any output)",
                  k.to.at.line);
    }
  }
  for (const Wire& wire : wiring) {
    const bool given = std::any_of(system.connections.begin(), system.connections.end(),
                                   [&](const Connection& k) { return is_wire(k, wire); });
    if (!given)
      components.fail("missing the connection {from: " + std::string(wire.from) +
                      ", to: " + wire.to +
                      "} (the paper's vehicle, motor and terrain are "
                      "wired as in the paper)");
  }
}

/// The motor on a connected supply: with a connection from motor.supply_current_a its
/// interface gets that output and its topic `motor_supply`. A replayed motor replays
/// motor_state only.
void read_motor_supply(Scenario& sc, const std::string& file) {
  for (ComponentDecl& motor : sc.structure.components) {
    if (motor.kind != "motor") continue;
    const MotorConfig& config = *sc.motor_named(motor.name);
    bool supply_read = false;
    for (const Connection& k : sc.structure.connections) {
      const bool reads_supply =
          k.from.component == motor.name && k.from.port == "supply_current_a";
      const bool feeds_open = k.to.component == motor.name && is_open_input(sc.structure, k.to);
      supply_read = supply_read || reads_supply;
      if (config.implementation == Implementation::replay && (reads_supply || feeds_open)) {
        const PortRef& at = reads_supply ? k.from : k.to;
        cosim::fail(file, at.at.key,
                    "the motor " + ticked(motor.name) + " replays a recording of " +
                        config.state_topic() + " only: " + ticked(at.text()) +
                        " cannot be connected (play it as builtin, external or exec)",
                    at.at.line);
      }
    }
    if (supply_read) motor.interface = motor_interface(motor.name, config, true);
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

/// `components:`: the paper's kinds into the role fields, the others into sc.components.
void read_components(const Section& top, Scenario& sc, std::vector<Participant>& participants) {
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
    const Section c(Value(top.file(), item.second, path, line_of(item.first)), kComponentKeys);
    if (!c.has("kind")) c.fail("", "missing `kind` (kinds: " + join(known_kinds()) + ")");
    const std::string kind = c.get("kind").text();
    ComponentDecl decl;
    decl.name = name;
    decl.kind = kind;
    decl.at = {path, key.line()};
    if (std::find(kPaperKinds.begin(), kPaperKinds.end(), kind) != kPaperKinds.end()) {
      // One vehicle and one floor, named as their kinds (their topics carry that name);
      // any number of motors, each named freely (topic `<name>_state`).
      if (kind != "motor" && name != kind)
        c.fail("kind", "the paper's " + ticked(kind) + " must be the component named " +
                           ticked(kind) + " (its topics carry that name), got " + ticked(name));
      if (kind != "motor" && sc.structure.find(name) != nullptr) c.fail("kind", "given twice");
      ParticipantConfig* role = nullptr;
      if (kind == "motor") {
        const bool first = motor_names(sc.structure).empty();
        if (!first && sc.extra_motors.size() + 1 >= kVehicleMaxMotors)
          c.fail("kind", "more motors than the vehicle takes (at most " +
                             std::to_string(kVehicleMaxMotors) + ")");
        const Section params = c.child("parameters", model_keys(kMotorKeys));
        MotorConfig m =
            read_motor(c, params, sc.drivetrain, sc.drive.supply_voltage_v, participants, name);
        MotorConfig& slot = first ? sc.motor : sc.extra_motors.emplace_back();
        slot = std::move(m);
        decl.interface = motor_interface(name, slot);
        decl.period_ns = slot.period_ns;
        role = &slot;
      } else if (kind == "vehicle") {
        sc.vehicle = read_vehicle(c, c.child("parameters", model_keys(kVehicleKeys)), participants);
        decl.interface = vehicle_interface(name);
        decl.period_ns = sc.vehicle.period_ns;
        role = &sc.vehicle;
      } else {
        sc.terrain = read_terrain(c, c.child("parameters", model_keys(kTerrainKeys)), participants);
        decl.interface = terrain_interface(name);
        decl.period_ns = sc.terrain.period_ns;
        role = &sc.terrain;
      }
      role->name = name;
      role->host = read_host(c, sc.hosts, role->implementation);
      decl.participant = role->name;
      decl.implementation = role->implementation;
      decl.host = role->host;
    } else {
      const ComponentKind* registered = kind_registry().find(kind);
      if (registered == nullptr) {
        const std::vector<std::string> kinds = known_kinds();
        c.fail("kind", "unknown kind " + ticked(kind) + " (kinds: " + join(kinds) + ")" +
                           did_you_mean(kind, kinds));
      }
      ComponentConfig component;
      component.name = name;
      component.kind = kind;
      Participant who = read_identity(c, component, {false, true});
      component.period_ns = registered->default_period_ns;
      read_period(c, component.period_ns, who);
      if (component.period_ns == 0) c.fail("", "missing a period (period_ms, or period_ns/us/s)");
      participants.push_back(who);
      component.host = read_host(c, sc.hosts, component.implementation);
      const Section params = c.child("parameters", registered->parameter_keys);
      component.setup = std::make_shared<const ComponentSetup>(
          registered->configure(Parameters(std::make_shared<const Parameters::Impl>(params))));
      decl.participant = name;
      decl.implementation = component.implementation;
      decl.host = component.host;
      decl.period_ns = component.period_ns;
      decl.interface = component.setup->interface;
      sc.components.push_back(std::move(component));
    }
    const std::vector<std::string> period_keys = c.present(kPeriodKeys);
    decl.period_at = period_keys.empty()
                         ? SourceRef{path, key.line()}
                         : SourceRef{c.path(period_keys[0]), c.get(period_keys[0]).line()};
    sc.structure.components.push_back(std::move(decl));
  }
  for (const char* kind : {"vehicle", "terrain"})
    if (sc.structure.find(kind) == nullptr)
      all.fail("missing the component " + ticked(kind) + " (kind " + ticked(kind) +
               "): the run needs the paper's vehicle, a motor and the terrain");
  if (motor_names(sc.structure).empty())
    all.fail("missing a component of kind `motor`: the run needs the paper's vehicle, a motor "
             "and the terrain");
}

Scenario read_scenario(const YAML::Node& root, const std::string& file) {
  const Section top(Value(file, root, "", 0), kTopKeys);
  Scenario sc;
  sc.name = read_name(top);
  sc.description = top.text("description", sc.description);
  if (top.has("vehicles")) sc.vehicle_ids = read_vehicle_ids(top, sc.vehicle_overrides);
  sc.drivetrain = read_drivetrain(top.child("drivetrain", kDrivetrainKeys));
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
  sc.orchestrator_host =
      read_host(top.child("orchestrator", kOrchestratorKeys), sc.hosts, Implementation::builtin);
  std::vector<Participant> participants;
  const bool components_form = top.has("components");
  if (components_form) {
    forbid(top, {"motor", "vehicle", "terrain"},
           "give the system either as `components:` and `connections:` or as the sections "
           "motor, vehicle and terrain, not both");
    read_components(top, sc, participants);
  } else {
    forbid(top, {"connections"}, "only used with `components:`");
    const Section motor = top.child("motor", kMotorKeys);
    sc.motor = read_motor(motor, motor, sc.drivetrain, sc.drive.supply_voltage_v, participants);
    sc.motor.host = read_host(motor, sc.hosts, sc.motor.implementation);
    const Section vehicle = top.child("vehicle", kVehicleKeys);
    sc.vehicle = read_vehicle(vehicle, vehicle, participants);
    sc.vehicle.host = read_host(vehicle, sc.hosts, sc.vehicle.implementation);
    const Section terrain = top.child("terrain", kTerrainKeys);
    sc.terrain = read_terrain(terrain, terrain, participants);
    sc.terrain.host = read_host(terrain, sc.hosts, sc.terrain.implementation);
  }
  const Section logger = top.child("logger", kLoggerKeys);
  sc.logger = read_logger(logger, participants);
  sc.logger.host = read_host(logger, sc.hosts, sc.logger.implementation);
  check_vehicle_drives(sc, top);
  check_names(file, participants);
  if (components_form) {
    sc.structure.connections = read_connections(top);
    read_motor_supply(sc, file);
  } else {
    sc.structure = role_structure(sc, top, participants);
  }
  check_structure(sc.structure, file);
  if (components_form) check_paper_wiring(sc.structure, file, top.get("components"));
  // Every stepped participant is a component: check_structure checked their periods
  // against the base tick.
  SimTimeNs largest_period_ns = 0;
  for (const ComponentDecl& c : sc.structure.components)
    largest_period_ns = std::max(largest_period_ns, c.period_ns);
  sc.end = read_end(top.child("end", kEndKeys), largest_period_ns);
  const Section analysis = top.child("analysis", kAnalysisKeys);
  sc.analysis.cruise_speed_fraction = analysis.number(
      "cruise_speed_fraction", sc.analysis.cruise_speed_fraction, Range{0.0, false, 1.0, false});
  const Section timeouts = top.child("timeouts", kTimeoutKeys);
  sc.step_timeout_ns = timeouts.seconds("step_s", sc.step_timeout_ns, kPositive);
  sc.join_timeout_ns = timeouts.seconds("join_s", sc.join_timeout_ns, kPositive);
  sc.network.lease_ns = timeouts.seconds("liveliness_s", sc.network.lease_ns, kPositive);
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

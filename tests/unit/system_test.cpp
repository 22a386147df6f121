// The system structure's check: every graph error is refused with one line naming the
// file and key, and a well-formed structure yields its topics and readers.
#include "cosim/system.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"

namespace cosim {
namespace {

constexpr SimTimeNs kTenMs = 10'000'000;

InputSpec input(const std::string& name, const std::string& unit, bool has_default = false) {
  InputSpec in;
  in.name = name;
  in.unit = unit;
  in.has_default = has_default;
  return in;
}

OutputSpec output(const std::string& name, const std::string& unit,
                  std::vector<std::string> depends_on = {}) {
  OutputSpec out;
  out.name = name;
  out.unit = unit;
  out.depends_on = std::move(depends_on);
  return out;
}

ComponentDecl component(const std::string& name, const std::string& kind,
                        ComponentInterface interface, SimTimeNs period_ns = kTenMs) {
  ComponentDecl c;
  c.name = name;
  c.kind = kind;
  c.period_ns = period_ns;
  c.interface = std::move(interface);
  c.at = {"components." + name, 3};
  c.period_at = {"components." + name + ".period_ms", 4};
  return c;
}

/// A battery whose terminal voltage depends on the current drawn at the same step.
ComponentDecl battery() {
  return component("battery", "battery",
                   {{input("current_a", "A")},
                    {output("terminal_voltage_v", "V", {"current_a"}), output("soc", "1")},
                    {}});
}

/// A motor whose supply current is state (dynamic) or follows its voltage (quasi-static).
ComponentDecl motor(bool dynamic) {
  ComponentInterface i;
  i.inputs = {input("supply_voltage_v", "V"), input("duty", "1", true)};
  i.outputs = {output("supply_current_a", "A",
                      dynamic ? std::vector<std::string>{"duty"}
                              : std::vector<std::string>{"duty", "supply_voltage_v"}),
               output("voltage_v", "V", {"duty", "supply_voltage_v"})};
  if (dynamic)
    i.topics = {{"motor_supply", {"supply_current_a"}, ""}, {"motor_state", {"voltage_v"}, ""}};
  return component("motor", "motor", i);
}

Connection connect(const std::string& from, const std::string& to, int index) {
  Connection k;
  EXPECT_EQ(parse_port_ref(from, k.from), "");
  EXPECT_EQ(parse_port_ref(to, k.to), "");
  const std::string key = "connections[" + std::to_string(index) + "]";
  k.from.at = {key + ".from", 10 + index};
  k.to.at = {key + ".to", 10 + index};
  return k;
}

SystemStructure battery_and_motor(bool dynamic) {
  SystemStructure s;
  s.components = {battery(), motor(dynamic)};
  s.connections = {connect("battery.terminal_voltage_v", "motor.supply_voltage_v", 0),
                   connect("motor.supply_current_a", "battery.current_a", 1)};
  return s;
}

std::string error_of(const SystemStructure& s) {
  try {
    check_structure(s, "s.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(SystemStructure, ABatteryFeedingADynamicMotorIsNoLoopAndHasItsTopicsAndReaders) {
  const SystemStructure s = battery_and_motor(true);
  EXPECT_EQ(error_of(s), "");
  const std::vector<TopicPlan> topics = s.topics();
  ASSERT_EQ(topics.size(), 3u);
  EXPECT_EQ(topics[0].topic, "battery_state");
  EXPECT_EQ(topics[0].writer, "battery");
  EXPECT_EQ(topics[0].outputs, (std::vector<std::string>{"terminal_voltage_v", "soc"}));
  EXPECT_EQ(topics[0].readers, std::vector<std::string>{"motor"});
  EXPECT_EQ(topics[1].topic, "motor_supply");
  EXPECT_EQ(topics[1].readers, std::vector<std::string>{"battery"});
  EXPECT_EQ(topics[2].topic, "motor_state");
  EXPECT_TRUE(topics[2].readers.empty());
}

TEST(SystemStructure, AQuasiStaticMotorOnABatteryIsAnAlgebraicLoopNamingItsComponents) {
  const std::string e = error_of(battery_and_motor(false));
  EXPECT_NE(e.find("s.yaml: connections["), std::string::npos) << e;
  EXPECT_NE(e.find("algebraic loop through "), std::string::npos) << e;
  EXPECT_NE(e.find("battery"), std::string::npos) << e;
  EXPECT_NE(e.find("motor"), std::string::npos) << e;
  EXPECT_NE(e.find("battery.terminal_voltage_v -> motor.supply_voltage_v"), std::string::npos) << e;
  EXPECT_NE(e.find("motor.supply_current_a -> battery.current_a"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(SystemStructure, AnOutputFedBackIntoItsOwnComponentWithFeedthroughIsALoop) {
  SystemStructure s;
  s.components = {component("gain", "gain", {{input("u", "1")}, {output("y", "1", {"u"})}, {}})};
  s.connections = {connect("gain.y", "gain.u", 0)};
  EXPECT_NE(error_of(s).find("s.yaml: connections[0].to: algebraic loop through gain: gain.y -> "
                             "gain.u"),
            std::string::npos)
      << error_of(s);
}

TEST(SystemStructure, AStateOutputFedBackIntoItsOwnComponentIsNoLoop) {
  SystemStructure s;
  s.components = {
      component("integrator", "integrator", {{input("u", "1")}, {output("y", "1")}, {}})};
  s.connections = {connect("integrator.y", "integrator.u", 0)};
  EXPECT_EQ(error_of(s), "");
}

TEST(SystemStructure, AnUnknownComponentIsNamedWithTheNearestName) {
  SystemStructure s = battery_and_motor(true);
  s.connections[0] = connect("batery.terminal_voltage_v", "motor.supply_voltage_v", 0);
  EXPECT_EQ(error_of(s),
            "s.yaml: connections[0].from: unknown component `batery` (components: battery, "
            "motor); did you mean `battery`? (line 10)");
}

TEST(SystemStructure, AnUnknownPortIsNamedWithTheComponentsPorts) {
  SystemStructure s = battery_and_motor(true);
  s.connections[0] = connect("battery.terminal_voltage", "motor.supply_voltage_v", 0);
  EXPECT_EQ(error_of(s),
            "s.yaml: connections[0].from: `battery` (kind `battery`) has no output "
            "`terminal_voltage` (outputs: terminal_voltage_v, soc); did you mean "
            "`terminal_voltage_v`? (line 10)");
}

TEST(SystemStructure, AConnectionFromAnInputOrToAnOutputIsRefused) {
  SystemStructure s = battery_and_motor(true);
  s.connections[0] = connect("battery.current_a", "motor.supply_voltage_v", 0);
  EXPECT_NE(error_of(s).find("`battery.current_a` is an input; a connection goes from an output"),
            std::string::npos);
  s = battery_and_motor(true);
  s.connections[0] = connect("battery.terminal_voltage_v", "motor.voltage_v", 0);
  EXPECT_NE(error_of(s).find("`motor.voltage_v` is an output; a connection goes to an input"),
            std::string::npos);
}

TEST(SystemStructure, AUnitMismatchNamesBothPortsAndTheirUnits) {
  SystemStructure s = battery_and_motor(true);
  s.connections[1] = connect("motor.voltage_v", "battery.current_a", 1);
  EXPECT_EQ(error_of(s),
            "s.yaml: connections[1].to: unit mismatch: `motor.voltage_v` is in V, "
            "`battery.current_a` in A (line 11)");
}

TEST(SystemStructure, ATypeMismatchIsRefused) {
  SystemStructure s = battery_and_motor(true);
  s.components[0].interface.inputs[0].type = SignalType::integer;
  EXPECT_EQ(error_of(s),
            "s.yaml: connections[1].to: type mismatch: `motor.supply_current_a` is real, "
            "`battery.current_a` is integer (line 11)");
}

TEST(SystemStructure, AnInputConnectedTwiceNamesTheFirstConnection) {
  SystemStructure s = battery_and_motor(true);
  s.connections.push_back(connect("battery.terminal_voltage_v", "motor.supply_voltage_v", 2));
  EXPECT_EQ(error_of(s),
            "s.yaml: connections[2].to: `motor.supply_voltage_v` is already connected from "
            "`battery.terminal_voltage_v` (connections[0].to); an input takes one connection "
            "(line 12)");
}

TEST(SystemStructure, AnInputThatTakesManyMayBeConnectedTwice) {
  SystemStructure s = battery_and_motor(true);
  s.components[1].interface.inputs[0].many = true;
  s.connections.push_back(connect("battery.terminal_voltage_v", "motor.supply_voltage_v", 2));
  EXPECT_EQ(error_of(s), "");
}

TEST(SystemStructure, AnUnconnectedInputWithoutDefaultIsRefusedButOneWithADefaultIsNot) {
  SystemStructure s = battery_and_motor(true);
  s.connections.pop_back();  // battery.current_a
  EXPECT_EQ(error_of(s),
            "s.yaml: components.battery: input `battery.current_a` (A) is not connected and has "
            "no default; add a connection {from: COMPONENT.PORT, to: battery.current_a} (line 3)");
  // motor.duty has a default and is never connected.
  EXPECT_EQ(error_of(battery_and_motor(true)), "");
}

TEST(SystemStructure, APeriodThatIsNotAMultipleOfTheBaseTickIsRefused) {
  SystemStructure s = battery_and_motor(true);
  s.components[0].period_ns = 4'000'000;
  s.components[1].period_ns = 10'000'000;
  EXPECT_EQ(error_of(s),
            "s.yaml: components.motor.period_ms: 10000000 ns must be a multiple of the base tick "
            "4000000 ns (the smallest period, `components.battery.period_ms`) (line 4)");
}

TEST(SystemStructure, TwoComponentsWritingOneTopicAreRefused) {
  SystemStructure s = battery_and_motor(true);
  s.components[0].interface.topics = {{"motor_state", {"terminal_voltage_v", "soc"}, ""}};
  EXPECT_NE(error_of(s).find("topic `motor_state` of `motor` is written by `battery` too"),
            std::string::npos)
      << error_of(s);
}

TEST(SystemStructure, AKindsTopicMustCarryDeclaredOutputsAndEveryOutput) {
  SystemStructure s = battery_and_motor(true);
  s.components[1].interface.topics = {{"motor_state", {"voltage_v"}, ""}};
  EXPECT_NE(error_of(s).find("output `supply_current_a` is in no topic"), std::string::npos);
  s.components[1].interface.topics = {{"motor_state", {"voltage_v", "supply_current_a", "x"}, ""}};
  EXPECT_NE(error_of(s).find("topic `motor_state` carries an undeclared output `x`"),
            std::string::npos);
}

TEST(SystemStructure, PortReferencesNeedExactlyOneDot) {
  PortRef ref;
  EXPECT_EQ(parse_port_ref("motor.duty", ref), "");
  EXPECT_EQ(ref.component, "motor");
  EXPECT_EQ(ref.port, "duty");
  for (const char* bad : {"motor", ".duty", "motor.", "a.b.c", ""})
    EXPECT_NE(parse_port_ref(bad, ref), "") << bad;
}

}  // namespace
}  // namespace cosim

namespace cosim {
namespace {

TEST(PaperStructure, TheRoleFormIsThePapersSystemWithItsTopicsAndReaders) {
  const Scenario sc = load_scenario(std::string(COSIM_SOURCE_DIR) + "/configs/paper/upslope.yaml");
  std::vector<std::string> components;
  for (const ComponentDecl& c : sc.structure.components) components.push_back(c.kind);
  EXPECT_EQ(components, (std::vector<std::string>{"vehicle", "motor", "terrain"}));
  EXPECT_EQ(sc.structure.connections.size(), 6u);
  const std::vector<TopicPlan> topics = sc.structure.topics();
  ASSERT_EQ(topics.size(), 4u);
  // Names and columns as the IDL types carry them (the recorded tables).
  EXPECT_EQ(topics[0].topic, TopicTraits<VehicleKinematics>::topic);
  EXPECT_EQ(topics[0].readers, (std::vector<std::string>{"motor", "terrain"}));
  EXPECT_EQ(topics[1].topic, TopicTraits<VehicleState>::topic);
  EXPECT_TRUE(topics[1].readers.empty());
  EXPECT_EQ(topics[2].topic, TopicTraits<MotorState>::topic);
  EXPECT_EQ(topics[2].readers, std::vector<std::string>{"vehicle"});
  EXPECT_EQ(topics[3].topic, TopicTraits<TerrainState>::topic);
  EXPECT_EQ(topics[3].readers, std::vector<std::string>{"vehicle"});
  auto columns = [](auto sample) {
    std::vector<std::string> names;
    TopicTraits<decltype(sample)>::fields(sample,
                                          [&](const char* name, auto&&) { names.push_back(name); });
    return names;
  };
  EXPECT_EQ(topics[0].outputs, columns(VehicleKinematics{}));
  EXPECT_EQ(topics[1].outputs, columns(VehicleState{}));
  EXPECT_EQ(topics[2].outputs, columns(MotorState{}));
  EXPECT_EQ(topics[3].outputs, columns(TerrainState{}));
}

TEST(PaperStructure, BatchTopicNamesFollowOneRule) {
  EXPECT_EQ(batch_topic_name(TopicTraits<MotorState>::topic), TopicTraits<MotorState>::batch_topic);
  EXPECT_EQ(batch_topic_name(TopicTraits<TerrainState>::topic),
            TopicTraits<TerrainState>::batch_topic);
  EXPECT_EQ(batch_topic_name(TopicTraits<VehicleKinematics>::topic),
            TopicTraits<VehicleKinematics>::batch_topic);
  EXPECT_EQ(batch_topic_name(TopicTraits<VehicleState>::topic),
            TopicTraits<VehicleState>::batch_topic);
}

TEST(PaperStructure, AQuasiStaticMotorDependsOnItsInputsAndADynamicOneOnItsState) {
  const Scenario quasi = load_scenario(std::string(COSIM_SOURCE_DIR) + "/configs/paper/flat.yaml");
  const Scenario dynamic = load_scenario(std::string(COSIM_SOURCE_DIR) +
                                         "/configs/examples/dynamic_motor_multirate.yaml");
  const auto torque_depends = [](const Scenario& sc) {
    return sc.structure.find("motor")->interface.output("shaft_torque_nm")->depends_on;
  };
  EXPECT_EQ(torque_depends(quasi),
            (std::vector<std::string>{"shaft_speed_radps", "supply_voltage_v", "duty"}));
  EXPECT_TRUE(torque_depends(dynamic).empty());
}

}  // namespace
}  // namespace cosim

// The fmu kind's reading of modelDescription.xml (FMI 2.0 and 3.0): variables, units,
// direct feedthrough, port names, and each refusal in one line.
#include "fmu/fmu_description.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace cosim {
namespace {

const std::vector<std::string> kFmi2Entries{"modelDescription.xml", "binaries/",
                                            "binaries/linux64/Lag.so"};
const std::vector<std::string> kFmi3Entries{"modelDescription.xml",
                                            "binaries/x86_64-linux/Lag3.so"};

std::string fmi2(const std::string& variables, const std::string& outputs,
                 const std::string& head = R"(fmiVersion="2.0")",
                 const std::string& kind = R"(<CoSimulation modelIdentifier="Lag"/>)") {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription )" +
         head + R"( modelName="Lag" guid="{abc}" generationTool="hand">
  )" + kind +
         R"(
  <TypeDefinitions><SimpleType name="Time"><Real quantity="Time" unit="s"/></SimpleType></TypeDefinitions>
  <ModelVariables>)" +
         variables + R"(</ModelVariables>
  <ModelStructure><Outputs>)" +
         outputs + R"(</Outputs></ModelStructure>
</fmiModelDescription>)";
}

const std::string kLagVariables = R"(
    <ScalarVariable name="u" valueReference="0" causality="input"><Real unit="V" start="0"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="input"><Integer start="2"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" initial="exact"><Real unit="V" start="0"/></ScalarVariable>
    <ScalarVariable name="body.v" valueReference="3" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="T" valueReference="4" causality="parameter" variability="fixed"><Real declaredType="Time" start="1" min="0.001" max="100"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="5"><Real/></ScalarVariable>
    <ScalarVariable name="on" valueReference="6" causality="output"><Boolean/></ScalarVariable>
)";

TEST(FmuDescription, ReadsAnFmi2CoSimulationModel) {
  const FmuDescription d = parse_fmu_description(
      fmi2(kLagVariables,
           R"(<Unknown index="3" dependencies=""/><Unknown index="4" dependencies="1 6"/>
      <Unknown index="7"/>)"),
      kFmi2Entries);
  EXPECT_EQ(d.fmi_major, 2);
  EXPECT_EQ(d.model_name, "Lag");
  EXPECT_EQ(d.token, "{abc}");
  EXPECT_EQ(d.generation_tool, "hand");
  EXPECT_EQ(d.binary_entry, "binaries/linux64/Lag.so");
  ASSERT_EQ(d.variables.size(), 6u);  // the local x is not kept
  const FmuVariable* y = d.find("y");
  ASSERT_NE(y, nullptr);
  EXPECT_EQ(y->causality, FmuCausality::output);
  EXPECT_EQ(y->unit, "V");
  EXPECT_TRUE(y->depends_on.empty());
  // body.v reads as a port name; it depends on u (index 1) and on the local x (index 6),
  // which is no input.
  const FmuVariable* derivative = d.find("body_v");
  ASSERT_NE(derivative, nullptr);
  EXPECT_EQ(derivative->name, "body.v");
  ASSERT_EQ(derivative->depends_on.size(), 1u);
  EXPECT_EQ(d.variables[derivative->depends_on[0]].name, "u");
  // No dependencies attribute: every input.
  const FmuVariable* on = d.find("on");
  ASSERT_NE(on, nullptr);
  EXPECT_EQ(on->type, FmuType::boolean);
  EXPECT_EQ(on->depends_on.size(), 2u);
  const FmuVariable* t = d.find("T");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->causality, FmuCausality::parameter);
  EXPECT_EQ(t->unit, "s");  // from its declared type
  EXPECT_TRUE(t->has_min && t->has_max);
  EXPECT_EQ(t->min, 0.001);
  EXPECT_EQ(t->max, 100.0);
  EXPECT_EQ(t->start, 1.0);
  EXPECT_EQ(d.find("k")->type, FmuType::int32);
}

TEST(FmuDescription, ReadsAnFmi3CoSimulationModel) {
  const std::string xml = R"(<?xml version="1.0"?>
<fmiModelDescription fmiVersion="3.0" modelName="Lag3" instantiationToken="{t3}" generationTool="x">
  <CoSimulation modelIdentifier="Lag3" canBeInstantiatedOnlyOncePerProcess="true"/>
  <UnitDefinitions><Unit name="m"/></UnitDefinitions>
  <TypeDefinitions><Float64Type name="Length" unit="m"/></TypeDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" start="0.5" declaredType="Length"/>
    <Float64 name="y" valueReference="2" causality="output" unit="m"/>
    <Int32 name="steps" valueReference="3" causality="output"/>
    <UInt8 name="level" valueReference="4" causality="parameter" variability="fixed" start="3" min="0" max="9"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1"/>
    <Output valueReference="3" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>)";
  const FmuDescription d = parse_fmu_description(xml, kFmi3Entries);
  EXPECT_EQ(d.fmi_major, 3);
  EXPECT_EQ(d.token, "{t3}");
  EXPECT_TRUE(d.can_be_instantiated_only_once_per_process);
  EXPECT_EQ(d.binary_entry, "binaries/x86_64-linux/Lag3.so");
  ASSERT_EQ(d.variables.size(), 4u);  // the independent variable is not a port
  EXPECT_EQ(d.find("u")->unit, "m");
  EXPECT_EQ(d.find("u")->start, 0.5);
  ASSERT_EQ(d.find("y")->depends_on.size(), 1u);
  EXPECT_TRUE(d.find("steps")->depends_on.empty());
  EXPECT_EQ(d.find("level")->type, FmuType::uint8);
}

/// The message of the FmuError that `xml` gives ("" if it reads).
std::string refusal(const std::string& xml,
                    const std::vector<std::string>& entries = kFmi2Entries) {
  try {
    parse_fmu_description(xml, entries);
  } catch (const FmuError& e) {
    return e.what();
  }
  return "";
}

TEST(FmuDescription, RefusesWhatItCannotPlay) {
  const std::string out = R"(<Unknown index="3"/>)";
  EXPECT_NE(refusal(fmi2(kLagVariables, out, R"(fmiVersion="1.0")"))
                .find("fmiVersion \"1.0\" is not supported"),
            std::string::npos);
  EXPECT_NE(refusal(fmi2(kLagVariables, out, R"(fmiVersion="2.0")",
                         R"(<ModelExchange modelIdentifier="Lag"/>)"))
                .find("no CoSimulation element"),
            std::string::npos);
  EXPECT_NE(refusal(fmi2(kLagVariables, out), {"modelDescription.xml", "binaries/win64/Lag.dll"})
                .find("no binary for this platform (binaries/linux64/Lag.so); the FMU holds "
                      "binaries/win64/Lag.dll"),
            std::string::npos);
  const std::string text = refusal(fmi2(
      kLagVariables +
          R"(<ScalarVariable name="label" valueReference="9" causality="input"><String start=""/></ScalarVariable>)",
      out));
  EXPECT_NE(text.find("variable \"label\""), std::string::npos) << text;
  EXPECT_NE(text.find("is of type String, which is not supported"), std::string::npos) << text;
  EXPECT_NE(refusal("<fmiModelDescription").find("not well-formed XML"), std::string::npos);
  EXPECT_NE(
      refusal(
          fmi2(
              kLagVariables +
                  R"(<ScalarVariable name="y!" valueReference="8" causality="output"><Real/></ScalarVariable>)"
                  R"(<ScalarVariable name="y?" valueReference="9" causality="output"><Real/></ScalarVariable>)",
              out))
          .find("both read as the port `y_`"),
      std::string::npos);
  EXPECT_NE(
      refusal(
          fmi2(
              R"(<ScalarVariable name="u" valueReference="0" causality="input"><Real/></ScalarVariable>)",
              ""))
          .find("no variable of causality output"),
      std::string::npos);
  // A local of an unsupported type is no port: it does not matter.
  EXPECT_EQ(
      refusal(fmi2(
          kLagVariables +
              R"(<ScalarVariable name="note" valueReference="9"><String start=""/></ScalarVariable>)",
          out)),
      "");
}

TEST(FmuDescription, NamesPortsAsRecordingColumns) {
  EXPECT_EQ(fmu_port_name("y"), "y");
  EXPECT_EQ(fmu_port_name("body.v"), "body_v");
  EXPECT_EQ(fmu_port_name("der(x)"), "der_x_");
  EXPECT_EQ(fmu_port_name("a[1]"), "a_1_");
  EXPECT_EQ(fmu_port_name("2nd"), "_2nd");
}

}  // namespace
}  // namespace cosim

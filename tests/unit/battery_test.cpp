// The equivalent-circuit battery pack: OCV table, series resistance, the RC pair's exact
// solution, coulomb counting, the empty and full limits, and config validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "battery/battery_model.hpp"

namespace cosim {
namespace {

/// A 2S pack without RC pair: 6.0 V empty, 8.4 V full, a knee at SoC 0.1.
BatteryConfig two_cell_pack() {
  BatteryConfig config;
  config.ocv_soc = {0.0, 0.1, 0.5, 1.0};
  config.ocv_voltage_v = {6.0, 6.8, 7.4, 8.4};
  config.capacity_ah = 2.0;
  config.series_resistance_ohm = 0.05;
  config.initial_soc = 1.0;
  return config;
}

/// The same pack with an RC pair, tau = R1 C1 = 20 s.
BatteryConfig two_cell_pack_with_rc() {
  BatteryConfig config = two_cell_pack();
  config.rc_resistance_ohm = 0.02;
  config.rc_capacitance_f = 1000.0;
  return config;
}

TEST(BatteryModel, OpenCircuitVoltageIsTheTableValueAtEachBreakpoint) {
  const BatteryConfig config = two_cell_pack();
  const BatteryModel pack(config);
  for (std::size_t i = 0; i < config.ocv_soc.size(); ++i) {
    EXPECT_EQ(pack.open_circuit_voltage_v(config.ocv_soc[i]), config.ocv_voltage_v[i])
        << "SoC " << config.ocv_soc[i];
  }
}

TEST(BatteryModel, OpenCircuitVoltageIsInterpolatedLinearlyBetweenBreakpoints) {
  const BatteryModel pack(two_cell_pack());
  EXPECT_NEAR(pack.open_circuit_voltage_v(0.05), 6.4, 1e-12);
  EXPECT_NEAR(pack.open_circuit_voltage_v(0.025), 6.2, 1e-12);
  EXPECT_NEAR(pack.open_circuit_voltage_v(0.3), 7.1, 1e-12);
  EXPECT_NEAR(pack.open_circuit_voltage_v(0.75), 7.9, 1e-12);
  EXPECT_NEAR(pack.open_circuit_voltage_v(0.9), 8.2, 1e-12);
}

TEST(BatteryModel, TerminalVoltageDropsByTheSeriesResistanceTimesTheCurrent) {
  const BatteryConfig config = two_cell_pack();
  for (double current_a : {0.0, 3.0, -1.5}) {
    BatteryModel pack(config);
    const BatteryOutputs out = pack.step({current_a}, 0.1);
    // V = OCV(SoC) - R0 I at the first step (no RC pair).
    EXPECT_EQ(out.open_circuit_voltage_v, 8.4) << "I " << current_a;
    EXPECT_EQ(out.terminal_voltage_v, 8.4 - config.series_resistance_ohm * current_a)
        << "I " << current_a;
    EXPECT_EQ(out.soc, 1.0);
    EXPECT_EQ(out.current_a, current_a);
    EXPECT_EQ(out.rc_voltage_v, 0.0);
    EXPECT_FALSE(out.empty);
    EXPECT_FALSE(out.full);
  }
}

TEST(BatteryModel, StateOfChargeFallsByTheChargeDrawn) {
  BatteryConfig config = two_cell_pack();
  config.initial_soc = 0.9;
  BatteryModel pack(config);
  const double current_a = 3.0;
  const double step_s = 1.0;
  const int steps = 1000;
  for (int k = 0; k < steps; ++k) {
    // The output at step k reports SoC(k) = SoC0 - k I dt / (3600 C).
    const double expected = config.initial_soc - k * current_a * step_s / (3600.0 * 2.0);
    const BatteryOutputs out = pack.step({current_a}, step_s);
    EXPECT_NEAR(out.soc, expected, 1e-12 * expected) << "step " << k;
    EXPECT_NEAR(out.open_circuit_voltage_v, pack.open_circuit_voltage_v(expected), 1e-12);
  }
  const double expected = config.initial_soc - steps * current_a * step_s / (3600.0 * 2.0);
  EXPECT_NEAR(pack.soc(), expected, 1e-12 * expected);
}

TEST(BatteryModel, ChargingRaisesTheStateOfCharge) {
  BatteryConfig config = two_cell_pack();
  config.initial_soc = 0.2;
  BatteryModel pack(config);
  const double current_a = -2.0;
  const double step_s = 0.5;
  const int steps = 2000;
  double previous_soc = config.initial_soc;
  for (int k = 0; k < steps; ++k) {
    const BatteryOutputs out = pack.step({current_a}, step_s);
    EXPECT_GT(pack.soc(), previous_soc) << "step " << k;
    EXPECT_GT(out.terminal_voltage_v, out.open_circuit_voltage_v) << "step " << k;
    previous_soc = pack.soc();
  }
  const double expected = config.initial_soc - steps * current_a * step_s / (3600.0 * 2.0);
  EXPECT_NEAR(pack.soc(), expected, 1e-12 * expected);
}

TEST(BatteryModel, RcVoltageFollowsTheExactExponentialAndRelaxesToR1TimesTheCurrent) {
  const BatteryConfig config = two_cell_pack_with_rc();
  BatteryModel pack(config);
  const double current_a = 15.0;
  const double step_s = 0.5;
  const double tau_s = config.rc_resistance_ohm * config.rc_capacitance_f;
  const double settled_v = config.rc_resistance_ohm * current_a;  // R1 I = 0.3 V
  const int steps = 1600;                                         // 40 tau
  for (int k = 0; k <= steps; ++k) {
    const BatteryOutputs out = pack.step({current_a}, step_s);
    // V_RC(t) = R1 I (1 - e^(-t/tau)) from rest, at t = k dt.
    const double expected_v = settled_v * (1.0 - std::exp(-k * step_s / tau_s));
    EXPECT_NEAR(out.rc_voltage_v, expected_v, 1e-12 * settled_v) << "step " << k;
    EXPECT_NEAR(out.terminal_voltage_v,
                out.open_circuit_voltage_v - config.series_resistance_ohm * current_a - expected_v,
                1e-12)
        << "step " << k;
  }
  EXPECT_NEAR(pack.rc_voltage_v(), settled_v, 1e-12 * settled_v);
}

TEST(BatteryModel, RcVoltageDecaysToZeroOnceTheCurrentStops) {
  const BatteryConfig config = two_cell_pack_with_rc();
  BatteryModel pack(config);
  pack.step({10.0}, 20.0);  // one tau: V_RC = R1 I (1 - 1/e)
  const double start_v = pack.rc_voltage_v();
  EXPECT_NEAR(start_v, 0.2 * (1.0 - std::exp(-1.0)), 1e-15);
  const double soc = pack.soc();
  for (int k = 1; k <= 100; ++k) {
    pack.step({0.0}, 1.0);
    EXPECT_NEAR(pack.rc_voltage_v(), start_v * std::exp(-k / 20.0), 1e-15) << "step " << k;
  }
  EXPECT_EQ(pack.soc(), soc);
}

TEST(BatteryModel, APackRunsEmptyWhenADischargeWouldTakeSocBelowZeroAndACurrentRecharges) {
  BatteryConfig config = two_cell_pack_with_rc();
  config.capacity_ah = 1.0;
  config.initial_soc = 0.01;
  BatteryModel pack(config);
  const double current_a = 30.0;  // 30 / 3600 of the capacity per 1 s step
  const double step_soc = current_a / 3600.0;

  BatteryOutputs out = pack.step({current_a}, 1.0);
  EXPECT_FALSE(out.empty);
  out = pack.step({current_a}, 1.0);  // from 0.01 - 1/120: this step would cross 0
  EXPECT_NEAR(out.soc, 0.01 - step_soc, 1e-15);
  EXPECT_FALSE(out.empty);
  EXPECT_EQ(pack.soc(), 0.0);

  // Empty: SoC held at 0, the OCV at OCV(0), the flag up for as long as SoC stays at 0.
  for (double held_a : {current_a, current_a, 0.0}) {
    const double rc_v = pack.rc_voltage_v();
    out = pack.step({held_a}, 1.0);
    EXPECT_EQ(out.soc, 0.0);
    EXPECT_TRUE(out.empty);
    EXPECT_FALSE(out.full);
    EXPECT_EQ(out.open_circuit_voltage_v, 6.0);
    EXPECT_EQ(out.rc_voltage_v, rc_v);
    EXPECT_EQ(out.terminal_voltage_v, 6.0 - config.series_resistance_ohm * held_a - rc_v);
    EXPECT_EQ(pack.soc(), 0.0);
  }

  // A charge raises SoC from 0 again and clears the flag.
  out = pack.step({-current_a}, 1.0);
  EXPECT_TRUE(out.empty);  // the instant of this step was still empty
  EXPECT_DOUBLE_EQ(pack.soc(), step_soc);
  out = pack.step({-current_a}, 1.0);
  EXPECT_FALSE(out.empty);
  EXPECT_DOUBLE_EQ(out.soc, step_soc);
  EXPECT_DOUBLE_EQ(pack.soc(), 2.0 * step_soc);
}

TEST(BatteryModel, LandingExactlyOnZeroIsNotYetEmpty) {
  BatteryConfig config = two_cell_pack();
  config.capacity_ah = 1.0;
  config.initial_soc = 0.5;
  BatteryModel pack(config);
  pack.step({1800.0}, 1.0);  // 0.5 - 1800 / 3600 = 0 exactly
  EXPECT_EQ(pack.soc(), 0.0);
  EXPECT_FALSE(pack.step({1.0}, 1.0).empty);  // at 0, but nothing was refused yet
  EXPECT_TRUE(pack.step({0.0}, 1.0).empty);   // the previous step would have gone below 0
}

TEST(BatteryModel, APackIsFullWhenAChargeWouldTakeSocAboveOneAndADischargeClearsIt) {
  BatteryConfig config = two_cell_pack();
  config.capacity_ah = 1.0;
  config.initial_soc = 0.99;
  BatteryModel pack(config);
  const double current_a = -30.0;
  const double step_soc = 30.0 / 3600.0;

  BatteryOutputs out = pack.step({current_a}, 1.0);
  EXPECT_FALSE(out.full);
  out = pack.step({current_a}, 1.0);  // from 0.99 + 1/120: this step would cross 1
  EXPECT_NEAR(out.soc, 0.99 + step_soc, 1e-15);
  EXPECT_FALSE(out.full);
  EXPECT_EQ(pack.soc(), 1.0);

  for (double held_a : {current_a, 0.0}) {
    out = pack.step({held_a}, 1.0);
    EXPECT_EQ(out.soc, 1.0);
    EXPECT_TRUE(out.full);
    EXPECT_FALSE(out.empty);
    EXPECT_EQ(out.open_circuit_voltage_v, 8.4);
    EXPECT_EQ(out.terminal_voltage_v, 8.4 - config.series_resistance_ohm * held_a);
  }

  out = pack.step({-current_a}, 1.0);
  EXPECT_TRUE(out.full);
  EXPECT_DOUBLE_EQ(pack.soc(), 1.0 - step_soc);
  EXPECT_FALSE(pack.step({0.0}, 1.0).full);
}

TEST(BatteryModel, APackThatStartsAtSocOneIsNotFlaggedFull) {
  BatteryModel pack(two_cell_pack());
  const BatteryOutputs out = pack.step({1.0}, 1.0);
  EXPECT_EQ(out.soc, 1.0);
  EXPECT_FALSE(out.full);
}

TEST(BatteryModel, IdenticalInputsGiveBitIdenticalOutputs) {
  BatteryModel first(two_cell_pack_with_rc());
  BatteryModel second(two_cell_pack_with_rc());
  for (int k = 0; k < 500; ++k) {
    const BatteryInputs in{5.0 * std::sin(0.01 * k)};
    const BatteryOutputs a = first.step(in, 0.01 * (1 + k % 3));
    const BatteryOutputs b = second.step(in, 0.01 * (1 + k % 3));
    ASSERT_EQ(a.terminal_voltage_v, b.terminal_voltage_v) << "step " << k;
    ASSERT_EQ(a.soc, b.soc) << "step " << k;
    ASSERT_EQ(a.rc_voltage_v, b.rc_voltage_v) << "step " << k;
  }
}

TEST(BatteryConfig, AUsablePackValidates) {
  EXPECT_EQ(two_cell_pack().validate(), "");
  EXPECT_EQ(two_cell_pack_with_rc().validate(), "");
  BatteryConfig two_points = two_cell_pack();
  two_points.ocv_soc = {0.0, 1.0};
  two_points.ocv_voltage_v = {6.0, 8.4};
  two_points.series_resistance_ohm = 0.0;
  two_points.initial_soc = 0.0;
  EXPECT_EQ(two_points.validate(), "");
}

struct BadField {
  const char* what;
  const char* key;
  std::function<void(BatteryConfig&)> spoil;
};

TEST(BatteryConfig, ValidateRefusesEachBadFieldNamingItsKey) {
  const BadField cases[] = {
      {"initial SoC below 0", "initial_soc", [](BatteryConfig& c) { c.initial_soc = -0.1; }},
      {"initial SoC above 1", "initial_soc", [](BatteryConfig& c) { c.initial_soc = 1.1; }},
      {"initial SoC NaN", "initial_soc", [](BatteryConfig& c) { c.initial_soc = std::nan(""); }},
      {"repeated SoC breakpoint", "ocv_soc",
       [](BatteryConfig& c) {
         c.ocv_soc = {0.0, 0.5, 0.5, 1.0};
       }},
      {"decreasing SoC breakpoints", "ocv_soc",
       [](BatteryConfig& c) {
         c.ocv_soc = {0.0, 0.6, 0.4, 1.0};
       }},
      {"table not covering SoC 0", "ocv_soc",
       [](BatteryConfig& c) {
         c.ocv_soc = {0.05, 0.1, 0.5, 1.0};
       }},
      {"table not covering SoC 1", "ocv_soc",
       [](BatteryConfig& c) {
         c.ocv_soc = {0.0, 0.1, 0.5, 0.95};
       }},
      {"single-point table", "ocv_soc",
       [](BatteryConfig& c) {
         c.ocv_soc = {0.0};
         c.ocv_voltage_v = {6.0};
       }},
      {"empty table", "ocv_soc",
       [](BatteryConfig& c) {
         c.ocv_soc.clear();
         c.ocv_voltage_v.clear();
       }},
      {"fewer voltages than breakpoints", "ocv_voltage_v",
       [](BatteryConfig& c) {
         c.ocv_voltage_v = {6.0, 6.8, 8.4};
       }},
      {"more voltages than breakpoints", "ocv_voltage_v",
       [](BatteryConfig& c) { c.ocv_voltage_v.push_back(8.5); }},
      {"zero open-circuit voltage", "ocv_voltage_v",
       [](BatteryConfig& c) { c.ocv_voltage_v[0] = 0.0; }},
      {"capacity 0", "capacity_ah", [](BatteryConfig& c) { c.capacity_ah = 0.0; }},
      {"negative capacity", "capacity_ah", [](BatteryConfig& c) { c.capacity_ah = -2.0; }},
      {"infinite capacity", "capacity_ah",
       [](BatteryConfig& c) { c.capacity_ah = std::numeric_limits<double>::infinity(); }},
      {"negative R0", "series_resistance_ohm",
       [](BatteryConfig& c) { c.series_resistance_ohm = -0.01; }},
      {"negative R1", "rc_resistance_ohm", [](BatteryConfig& c) { c.rc_resistance_ohm = -0.01; }},
      {"R1 > 0 with C1 = 0", "rc_capacitance_f",
       [](BatteryConfig& c) {
         c.rc_resistance_ohm = 0.02;
         c.rc_capacitance_f = 0.0;
       }},
      {"negative C1", "rc_capacitance_f", [](BatteryConfig& c) { c.rc_capacitance_f = -1.0; }},
  };
  for (const BadField& bad : cases) {
    BatteryConfig config = two_cell_pack();
    bad.spoil(config);
    const std::string why = config.validate();
    EXPECT_EQ(why.rfind(std::string(bad.key) + ": ", 0), 0u)
        << bad.what << ": got \"" << why << "\"";
    EXPECT_GT(why.size(), std::string(bad.key).size() + 2) << bad.what;
    EXPECT_EQ(why.find('\n'), std::string::npos) << bad.what;
  }
}

TEST(BatteryConfig, ValidateNamesTheFirstBadFieldInKeyOrder) {
  BatteryConfig config = two_cell_pack();
  config.initial_soc = 2.0;
  config.capacity_ah = 0.0;
  EXPECT_EQ(config.validate().rfind("capacity_ah: ", 0), 0u) << config.validate();
}

TEST(BatteryModel, ConstructorRefusesAnUnusableConfigWithValidatesText) {
  BatteryConfig config = two_cell_pack();
  config.initial_soc = 1.1;
  try {
    const BatteryModel pack(config);
    FAIL() << "an initial SoC of 1.1 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), config.validate());
  }
}

}  // namespace
}  // namespace cosim

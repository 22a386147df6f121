// The lockstep protocol: LockstepRunner's phases A-B-C with fake participants, the
// InputPort's zero-order hold, and the three real participants run in memory.
#include "cosim/lockstep.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "test_helpers.hpp"

namespace cosim {
namespace {

using namespace cosim::test;

constexpr SimTimeNs kMs = 1'000'000;

/// A participant with one input (a double per step from a producer with the same period)
/// that logs its phases and the inputs it stepped with.
class FakeParticipant final : public SteppedParticipant {
 public:
  explicit FakeParticipant(SimTimeNs period_ns, Step finish_at = -1)
      : input("fake_input", period_ns, {"ev1"}), period_ns_(period_ns), finish_at_(finish_at) {}

  const std::string& role() const override { return role_; }
  const std::string& name() const override { return role_; }
  SimTimeNs period_ns() const override { return period_ns_; }
  void publish_state_outputs(Step n, SimTimeNs /*time_ns*/) override {
    log.push_back("A" + std::to_string(n));
  }
  std::string missing_inputs(SimTimeNs time_ns) const override {
    return input.missing_at(time_ns, ids_);
  }
  StepResult step(Step n, SimTimeNs time_ns) override {
    log.push_back("C" + std::to_string(n));
    const double* sample = input.at(0, time_ns);
    used.push_back(sample != nullptr ? *sample : -1.0);
    return n == finish_at_ ? StepResult::finished : StepResult::running;
  }

  /// Delivers the value 100 + n for step n.
  void feed(Step n) { ASSERT_EQ(input.deliver("ev1", n, 100.0 + static_cast<double>(n)), ""); }

  InputPort<double> input;
  std::vector<std::string> log;
  std::vector<double> used;

 private:
  const std::string role_ = "fake";
  const std::vector<std::string> ids_{"ev1"};
  SimTimeNs period_ns_;
  Step finish_at_;
};

using Log = std::vector<std::string>;

// ---------------------------------------------------------------------------------------
// LockstepRunner.

TEST(LockstepRunner, PublishesPhaseABeforeItNeedsInputs) {
  FakeParticipant p(10 * kMs);
  LockstepRunner runner(p, 10);
  EXPECT_EQ(runner.advance(), LockstepRunner::Progress::advanced);
  EXPECT_EQ(p.log, Log{"A0"});
  EXPECT_EQ(runner.next_step(), 0);
  EXPECT_EQ(runner.waiting_for(), "fake_input step 0 for ev1");
  // Blocked: phase A is not published again.
  EXPECT_EQ(runner.advance(), LockstepRunner::Progress::blocked);
  EXPECT_EQ(p.log, Log{"A0"});
}

TEST(LockstepRunner, BlocksWithoutItsInputsAndAdvancesWhenTheyArrive) {
  FakeParticipant p(10 * kMs);
  LockstepRunner runner(p, 10);
  runner.advance();
  p.feed(0);
  EXPECT_EQ(runner.advance(), LockstepRunner::Progress::advanced);
  EXPECT_EQ(p.log, (Log{"A0", "C0", "A1"}));
  EXPECT_EQ(runner.last_completed_step(), 0);
  p.feed(1);
  p.feed(2);
  EXPECT_EQ(runner.advance(), LockstepRunner::Progress::advanced);
  EXPECT_EQ(p.log, (Log{"A0", "C0", "A1", "C1", "A2", "C2", "A3"}));
  EXPECT_EQ(runner.next_step(), 3);
  EXPECT_EQ(runner.advance(), LockstepRunner::Progress::blocked);
}

TEST(LockstepRunner, NeverStepsWithInputsStampedForAnotherStep) {
  FakeParticipant p(10 * kMs);
  LockstepRunner runner(p, 10);
  p.feed(1);
  p.feed(2);
  runner.advance();
  EXPECT_EQ(p.log, Log{"A0"});  // samples of later steps do not stand in for step 0
  EXPECT_TRUE(p.used.empty());
  p.feed(0);
  runner.advance();
  EXPECT_EQ(p.used, (std::vector<double>{100.0, 101.0, 102.0}));
  EXPECT_EQ(runner.next_step(), 3);
}

TEST(LockstepRunner, DoesNotBeginStepsFromTheStepLimit) {
  FakeParticipant p(10 * kMs);
  LockstepRunner runner(p, 10);
  for (Step n = 0; n < 5; ++n) p.feed(n);
  EXPECT_EQ(runner.advance(2), LockstepRunner::Progress::advanced);
  EXPECT_EQ(p.log, (Log{"A0", "C0", "A1", "C1"}));
  EXPECT_EQ(runner.advance(2), LockstepRunner::Progress::blocked);
  runner.advance();
  EXPECT_EQ(runner.next_step(), 5);
}

TEST(LockstepRunner, RunsToItsLastStepThenIsDone) {
  FakeParticipant p(10 * kMs);
  LockstepRunner runner(p, 3);
  for (Step n = 0; n <= 5; ++n) p.feed(n);
  EXPECT_EQ(runner.advance(), LockstepRunner::Progress::advanced);
  EXPECT_TRUE(runner.done());
  EXPECT_FALSE(runner.finished_early());
  EXPECT_EQ(runner.last_completed_step(), 3);
  EXPECT_EQ(runner.time_of(3), 30 * kMs);
  EXPECT_EQ(runner.advance(), LockstepRunner::Progress::done);
  EXPECT_EQ(runner.waiting_for(), "");
  EXPECT_EQ(p.log.back(), "C3");
}

TEST(LockstepRunner, AParticipantThatFinishesBeforeTheLastStepFinishedEarly) {
  FakeParticipant p(10 * kMs, /*finish_at=*/2);
  LockstepRunner runner(p, 10);
  for (Step n = 0; n <= 5; ++n) p.feed(n);
  runner.advance();
  EXPECT_TRUE(runner.done());
  EXPECT_TRUE(runner.finished_early());
  EXPECT_EQ(runner.last_completed_step(), 2);
  EXPECT_EQ(runner.advance(), LockstepRunner::Progress::done);
}

TEST(LockstepRunner, FinishingAtTheLastStepIsNotEarly) {
  FakeParticipant p(10 * kMs, /*finish_at=*/3);
  LockstepRunner runner(p, 3);
  for (Step n = 0; n <= 3; ++n) p.feed(n);
  runner.advance();
  EXPECT_TRUE(runner.done());
  EXPECT_FALSE(runner.finished_early());
}

TEST(LastStepFor, IsTheLastStepNotAfterTheEndTime) {
  EXPECT_EQ(last_step_for(60 * kNanosPerSecond, 200 * kMs), 300);
  EXPECT_EQ(last_step_for(10 * kMs, 3 * kMs), 3);
  EXPECT_EQ(last_step_for(10 * kMs, 10 * kMs), 1);
  static_assert(last_step_for(1000, 1000) == 1);
}

// ---------------------------------------------------------------------------------------
// InputPort.

/// A port of `producer_period_ns` holding the value n for each step n below `steps`.
InputPort<double> filled_port(SimTimeNs producer_period_ns, Step steps) {
  InputPort<double> port("in", producer_period_ns, {"ev1", "ev2"});
  for (Step n = 0; n < steps; ++n) {
    port.deliver("ev1", n, static_cast<double>(n));
    port.deliver("ev2", n, -static_cast<double>(n));
  }
  return port;
}

TEST(InputPort, ASlowConsumerReadsEveryTenthStepOfAFastProducer) {
  // Consumer period 10 ms, producer 1 ms: step k of the consumer holds producer step 10 k.
  const InputPort<double> port = filled_port(1 * kMs, 101);
  for (Step k = 0; k <= 10; ++k) {
    const double* sample = port.at(0, k * 10 * kMs);
    ASSERT_NE(sample, nullptr) << "consumer step " << k;
    EXPECT_EQ(*sample, static_cast<double>(10 * k));
    EXPECT_EQ(*port.at(1, k * 10 * kMs), -static_cast<double>(10 * k));
  }
}

TEST(InputPort, AFastConsumerHoldsTheSlowProducersLastStep) {
  // Consumer period 1 ms, producer 10 ms: step j holds producer step floor(j / 10).
  const InputPort<double> port = filled_port(10 * kMs, 11);
  for (Step j = 0; j <= 100; ++j) {
    const double* sample = port.at(0, j * kMs);
    ASSERT_NE(sample, nullptr) << "consumer step " << j;
    EXPECT_EQ(*sample, static_cast<double>(j / 10)) << "consumer step " << j;
  }
}

TEST(InputPort, ReleaseBeforeDropsOnlySamplesNoLaterStepNeeds) {
  InputPort<double> fast = filled_port(1 * kMs, 10);
  fast.release_before(5 * kMs);
  EXPECT_EQ(fast.at(0, 4 * kMs), nullptr);
  EXPECT_EQ(fast.at(1, 0), nullptr);
  for (Step n = 5; n < 10; ++n) EXPECT_NE(fast.at(0, n * kMs), nullptr) << n;

  // A 10 ms producer's step 1 still holds at 15 ms: it is kept.
  InputPort<double> slow = filled_port(10 * kMs, 3);
  slow.release_before(15 * kMs);
  EXPECT_EQ(slow.at(0, 0), nullptr);
  ASSERT_NE(slow.at(0, 15 * kMs), nullptr);
  EXPECT_EQ(*slow.at(0, 15 * kMs), 1.0);
  EXPECT_EQ(*slow.at(1, 20 * kMs), -2.0);
}

TEST(InputPort, NamesTheFirstMissingVehicleWhateverOrderTheSamplesArriveIn) {
  const std::vector<std::string> ids{"ev1", "ev2", "ev3"};
  InputPort<double> port("in", 10 * kMs, ids);
  EXPECT_EQ(port.missing_at(0, ids), "in step 0 for ev1");
  ASSERT_EQ(port.deliver("ev1", 0, 1.0), "");
  EXPECT_EQ(port.missing_at(0, ids), "in step 0 for ev2");
  ASSERT_EQ(port.deliver("ev3", 0, 3.0), "");
  EXPECT_EQ(port.missing_at(0, ids), "in step 0 for ev2");
  EXPECT_EQ(port.missing_at(10 * kMs, ids), "in step 1 for ev1");  // another instant
  ASSERT_EQ(port.deliver("ev2", 0, 2.0), "");
  EXPECT_EQ(port.missing_at(0, ids), "");
  EXPECT_EQ(port.missing_at(0, ids), "");
  // Once step 0 is released its samples are gone, and the port says so.
  port.release_before(10 * kMs);
  ASSERT_EQ(port.deliver("ev1", 1, 1.5), "");
  EXPECT_EQ(port.missing_at(10 * kMs, ids), "in step 1 for ev2");
  EXPECT_EQ(port.at(0, 0), nullptr);
}

TEST(InputPort, StoresEachSampleAtItsOwnVehicleInOrderOrNot) {
  const std::vector<std::string> ids{"ev1", "ev10", "ev2"};
  InputPort<double> port("in", 10 * kMs, ids);
  // In the scenario's order (the usual one), then backwards, then skipping about.
  ASSERT_EQ(port.deliver("ev1", 0, 1.0), "");
  ASSERT_EQ(port.deliver("ev10", 0, 10.0), "");
  ASSERT_EQ(port.deliver("ev2", 0, 2.0), "");
  ASSERT_EQ(port.deliver("ev2", 1, 2.5), "");
  ASSERT_EQ(port.deliver("ev10", 1, 10.5), "");
  EXPECT_EQ(port.deliver("ev3", 1, 3.5), "unknown vehicle id 'ev3'");
  ASSERT_EQ(port.deliver("ev1", 1, 1.5), "");
  EXPECT_EQ(port.deliver("ev1", 1, 1.5), "step 1 for ev1 was already received");
  for (const SimTimeNs t : {SimTimeNs{0}, 10 * kMs}) {
    const double late = t > 0 ? 0.5 : 0.0;
    ASSERT_NE(port.at(0, t), nullptr);
    EXPECT_EQ(*port.at(0, t), 1.0 + late);
    ASSERT_NE(port.at(1, t), nullptr);
    EXPECT_EQ(*port.at(1, t), 10.0 + late);
    ASSERT_NE(port.at(2, t), nullptr);
    EXPECT_EQ(*port.at(2, t), 2.0 + late);
  }
}

TEST(InputPort, RefusesUnknownVehicleIds) {
  InputPort<double> port("in", 10 * kMs, {"ev1"});
  EXPECT_EQ(port.deliver("ev9", 0, 1.0), "unknown vehicle id 'ev9'");
  EXPECT_EQ(port.at(0, 0), nullptr);
  EXPECT_EQ(port.missing_at(0, {"ev1"}), "in step 0 for ev1");
  EXPECT_EQ(port.deliver("ev1", 0, 1.0), "");
  EXPECT_EQ(port.missing_at(0, {"ev1"}), "");
}

TEST(InputPort, RefusesDuplicatePastAndFarFutureSteps) {
  InputPort<double> port("terrain_state", 10 * kMs, {"ev1"});
  EXPECT_EQ(port.deliver("ev1", 4, 1.0), "");
  EXPECT_EQ(port.deliver("ev1", 4, 2.0), "step 4 for ev1 was already received");
  EXPECT_EQ(*port.at(0, 40 * kMs), 1.0);       // the first one stands
  EXPECT_EQ(port.deliver("ev1", 2, 1.0), "");  // any order, while still ahead
  port.release_before(50 * kMs);               // steps 0..4 are done
  EXPECT_EQ(port.deliver("ev1", 3, 1.0), "step 3 for ev1 is in the past (steps before 5 are done)");
  EXPECT_EQ(port.deliver("ev1", 5 + InputPort<double>::kMaxLeadSteps + 1, 1.0),
            "step 1048582 is too far in the future (now at step 5)");
  EXPECT_EQ(port.deliver("ev1", 5 + InputPort<double>::kMaxLeadSteps, 1.0), "");
}

TEST(InputPort, AcceptsAndDropsAFasterProducersIntermediateSteps) {
  // A 10 ms consumer of a 1 ms producer needs its steps 0, 10, 20, ...
  InputPort<double> port("motor_state", 1 * kMs, {"ev1"}, 10 * kMs);
  EXPECT_TRUE(port.needed(10));
  EXPECT_FALSE(port.needed(11));
  EXPECT_EQ(port.deliver("ev1", 0, 0.0), "");
  port.release_before(10 * kMs);
  for (Step n = 1; n < 10; ++n) EXPECT_EQ(port.deliver("ev1", n, 1.0), "") << n;
  EXPECT_EQ(port.deliver("ev1", 0, 0.0),
            "step 0 for ev1 is in the past (steps before 10 are done)");
  EXPECT_EQ(port.deliver("ev1", 10, 10.0), "");
  EXPECT_EQ(*port.at(0, 10 * kMs), 10.0);
}

TEST(InputPort, NamesTheFirstVehicleWithoutASample) {
  InputPort<double> port("motor_state", 200 * kMs, {"ev1", "ev2"});
  port.deliver("ev1", 3, 1.0);
  EXPECT_EQ(port.missing_at(700 * kMs, {"ev1", "ev2"}), "motor_state step 3 for ev2");
}

// ---------------------------------------------------------------------------------------
// The real participants, in memory.

/// Every double of the vehicle's samples, in field order.
std::vector<double> doubles_of(const std::vector<VehicleState>& samples) {
  struct Collect {
    std::vector<double>& out;
    void operator()(const char*, std::int64_t value) { out.push_back(static_cast<double>(value)); }
    void operator()(const char*, double value) { out.push_back(value); }
    void operator()(const char*, std::string_view) {}
  };
  std::vector<double> out;
  for (const VehicleState& s : samples) visit_sample(s, Collect{out});
  return out;
}

const VehicleState* sample_at(const std::vector<VehicleState>& samples, SimTimeNs time_ns) {
  for (const VehicleState& s : samples)
    if (static_cast<SimTimeNs>(s.sim_time_ns()) == time_ns) return &s;
  return nullptr;
}

TEST(InMemoryCoSimulation, RealParticipantsReproduceTheFlatFloorRun) {
  const Scenario scenario = paper_scenario("flat");
  CoSimulation sim(scenario);
  const SimTimeNs end =
      sim.run({CoSimulation::kVehicle, CoSimulation::kMotor, CoSimulation::kTerrain});
  EXPECT_TRUE(sim.runners[CoSimulation::kVehicle].finished_early());
  const auto& samples = sim.vehicle_state.written;
  ASSERT_FALSE(samples.empty());
  EXPECT_EQ(static_cast<SimTimeNs>(samples.back().sim_time_ns()), end);
  EXPECT_EQ(samples.back().velocity_mps(), 0.0);

  double top = 0.0;
  for (const VehicleState& s : samples) top = std::max(top, s.velocity_mps());
  EXPECT_NEAR(top, 1.0132, 1e-3);  // v_max of eq. 22

  const VehicleState* at_cutoff = sample_at(samples, 10 * kNanosPerSecond);
  ASSERT_NE(at_cutoff, nullptr);
  EXPECT_NEAR(at_cutoff->position_m(), 9.12, 0.01 * 9.12);  // Table 2: 4.25 + 4.87 m
  // The stop comes about v / (mu g) = 0.76 s after cut-off (section 5.1), within a step.
  EXPECT_GT(end, 10 * kNanosPerSecond + 600 * kMs);
  EXPECT_LE(end, 10 * kNanosPerSecond + 1000 * kMs);
}

TEST(InMemoryCoSimulation, ResultDoesNotDependOnTheOrderRunnersAreAdvanced) {
  const Scenario scenario = paper_scenario("flat");
  CoSimulation forwards(scenario);
  CoSimulation backwards(scenario);
  const SimTimeNs end_forwards =
      forwards.run({CoSimulation::kVehicle, CoSimulation::kMotor, CoSimulation::kTerrain});
  const SimTimeNs end_backwards =
      backwards.run({CoSimulation::kTerrain, CoSimulation::kMotor, CoSimulation::kVehicle});
  EXPECT_EQ(end_forwards, end_backwards);
  const std::vector<double> a = doubles_of(forwards.vehicle_state.written);
  const std::vector<double> b = doubles_of(backwards.vehicle_state.written);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

}  // namespace
}  // namespace cosim

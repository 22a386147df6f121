// The orchestrator's judgement (services/orchestrator/supervision.hpp): who the run
// expects, how status reports are taken, which endpoints have not matched, and who is named
// when the run stops moving.
#include "orchestrator/supervision.hpp"

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace cosim {
namespace {

using namespace std::chrono_literals;
using Clock = SupervisionClock;

Scenario camera_cruise() {
  return load_scenario(test::source_path("configs/examples/camera_cruise.yaml"));
}

StatusReport report(const std::string& name, const std::string& role, const std::string& origin,
                    Step last_step = -1) {
  StatusReport r;
  r.run_id = "run-1";
  r.name = name;
  r.role = role;
  r.origin = origin;
  r.state = ParticipantState::running;
  r.last_step = last_step;
  return r;
}

TEST(Supervision, TheRunExpectsEveryComponentsParticipantUnderItsKindAndTheLogger) {
  const Roster roster = expected_participants(camera_cruise());
  const std::map<std::string, std::string> roles{
      {"vehicle", "vehicle"},        {"motor", "motor"},
      {"terrain", "terrain"},        {"pack", "battery"},
      {"camera", "position_sensor"}, {"cruise", "speed_controller"},
      {"logger", "logger"}};
  ASSERT_EQ(roster.size(), roles.size());
  for (const auto& [name, role] : roles) {
    ASSERT_EQ(roster.count(name), 1u) << name;
    EXPECT_EQ(roster.at(name).role, role) << name;
    EXPECT_EQ(roster.at(name).steps, name != "logger") << name;
  }
}

TEST(Supervision, TheFirstToClaimANameHoldsItAndOthersAreRefusedOrIgnored) {
  Roster roster = expected_participants(camera_cruise());
  const auto now = Clock::now();
  EXPECT_EQ(apply_status(roster, "run-1", report("pack", "battery", "AAAA"), now),
            StatusVerdict::taken);
  EXPECT_EQ(roster.at("pack").guid_prefix, "AAAA");
  EXPECT_TRUE(roster.at("pack").seen);
  EXPECT_EQ(apply_status(roster, "run-1", report("pack", "battery", "BBBB"), now),
            StatusVerdict::refused);
  EXPECT_EQ(roster.at("pack").guid_prefix, "AAAA");
  // Another run of the domain, an unknown name, a known name under another role.
  StatusReport other = report("pack", "battery", "CCCC");
  other.run_id = "run-2";
  EXPECT_EQ(apply_status(roster, "run-1", other, now), StatusVerdict::other_run);
  EXPECT_EQ(apply_status(roster, "run-1", report("intruder", "battery", "DDDD"), now),
            StatusVerdict::stranger);
  EXPECT_EQ(apply_status(roster, "run-1", report("pack", "motor", "EEEE"), now),
            StatusVerdict::stranger);
}

TEST(Supervision, AParticipantOfAnEarlierRunWithTheSameRunIdCannotClaimItsName) {
  Roster roster = expected_participants(camera_cruise());
  const auto now = Clock::now();
  // Left over from a killed run with this run id: it reports step 3800 before START.
  EXPECT_EQ(apply_status(roster, "run-1", report("terrain", "terrain", "OLD0", 3800), now),
            StatusVerdict::stale);
  EXPECT_TRUE(roster.at("terrain").guid_prefix.empty());
  EXPECT_FALSE(roster.at("terrain").seen);
  // The run's own terrain then claims the name, and the old one stays out.
  EXPECT_EQ(apply_status(roster, "run-1", report("terrain", "terrain", "NEW0"), now),
            StatusVerdict::taken);
  EXPECT_EQ(apply_status(roster, "run-1", report("terrain", "terrain", "OLD0", 3801), now),
            StatusVerdict::refused);
  EXPECT_EQ(roster.at("terrain").guid_prefix, "NEW0");
}

TEST(Supervision, ProgressIsWhenTheLastStepChangesNotWhenAReportArrives) {
  Roster roster = expected_participants(camera_cruise());
  const auto t0 = Clock::now();
  apply_status(roster, "run-1", report("camera", "position_sensor", "AAAA"), t0 - 1s);
  apply_status(roster, "run-1", report("camera", "position_sensor", "AAAA", 3), t0);
  apply_status(roster, "run-1", report("camera", "position_sensor", "AAAA", 3), t0 + 5s);
  EXPECT_EQ(roster.at("camera").last_progress, t0);
  EXPECT_EQ(roster.at("camera").last_report, t0 + 5s);
  apply_status(roster, "run-1", report("camera", "position_sensor", "AAAA", 4), t0 + 6s);
  EXPECT_EQ(roster.at("camera").last_progress, t0 + 6s);
  EXPECT_EQ(roster.at("camera").last_step, 4);
}

TEST(Supervision, AnUnmatchedPairIsNamedWriterSideFirstAndASilentSideIsTrusted) {
  Roster roster;
  roster["pack"] = Expected("battery", true, "");
  roster["motor"] = Expected("motor", true, "");
  roster["pack"].guid_prefix = "PACK";
  roster["motor"].guid_prefix = "MOTOR";
  const std::vector<TopicLink> links{{"pack_state", "pack", {"motor"}}};
  // Neither reports `matched` (another implementation): trusted.
  EXPECT_EQ(unmatched_pair(links, roster), "");
  roster["pack"].matched = {{"pack_state", {"SOMEONE"}}};
  EXPECT_EQ(unmatched_pair(links, roster), "pack's pack_state writer has not matched motor");
  roster["pack"].matched = {{"pack_state", {"MOTOR"}}};
  roster["motor"].matched = {{"pack_state", {}}};
  EXPECT_EQ(unmatched_pair(links, roster), "motor's pack_state reader has not matched pack");
  roster["motor"].matched = {{"pack_state", {"PACK"}}};
  EXPECT_EQ(unmatched_pair(links, roster), "");
}

TEST(Supervision, AStuckRunNamesWhoHasNotDeliveredWhatOthersWaitFor) {
  const Scenario scenario = camera_cruise();
  Roster roster = expected_participants(scenario);
  const auto t0 = Clock::now();
  for (auto& [name, e] : roster) {
    e.seen = true;
    e.state = ParticipantState::running;
    e.last_progress = t0;
    e.last_report = t0;
    e.last_step = 100;
  }
  // The motor waits for the pack's step 100; the pack has gone silent at step 99.
  roster.at("motor").waiting = Wait{"pack_state", 100};
  roster.at("pack").last_step = 99;
  // Within the step timeout nothing is said.
  EXPECT_EQ(diagnose_hang(scenario, roster, 0.0, t0 + 1s), "");
  const auto later = t0 + std::chrono::nanoseconds(scenario.step_timeout_ns) + 1s;
  for (auto& [name, e] : roster)
    if (name != "pack") e.last_report = later;  // everyone else still reports
  const std::string stuck = diagnose_hang(scenario, roster, 0.0, later);
  EXPECT_NE(stuck.find("run stuck for 10.0 s"), std::string::npos) << stuck;
  EXPECT_NE(stuck.find("pack (role battery) has not delivered pack_state step 100 (last "
                       "completed step 99, silent for 11.0 s)"),
            std::string::npos)
      << stuck;
  EXPECT_NE(stuck.find("motor waits for pack_state step 100"), std::string::npos) << stuck;
  // A paced run gets a step's wall time more: at factor 0.001 a 50 ms step takes 50 s.
  EXPECT_EQ(diagnose_hang(scenario, roster, 0.001, later), "");
}

TEST(Supervision, AWaitForABatchTopicNamesItsWriter) {
  const Scenario scenario = camera_cruise();
  Roster roster = expected_participants(scenario);
  const auto t0 = Clock::now();
  for (auto& [name, e] : roster) {
    e.state = ParticipantState::running;
    e.last_progress = t0;
    e.last_report = t0 + 20s;
  }
  roster.at("vehicle").waiting = Wait{"motor_state_batch", 7};
  const std::string stuck = diagnose_hang(scenario, roster, 0.0, t0 + 20s);
  EXPECT_NE(stuck.find("motor (role motor) has not delivered motor_state_batch step 7"),
            std::string::npos)
      << stuck;
}

TEST(Supervision, FinishedParticipantsAndTheLoggerDoNotCountAsStuck) {
  const Scenario scenario = camera_cruise();
  Roster roster = expected_participants(scenario);
  const auto t0 = Clock::now();
  for (auto& [name, e] : roster) {
    e.state = e.steps ? ParticipantState::finished : ParticipantState::running;
    e.last_progress = t0;
  }
  EXPECT_EQ(diagnose_hang(scenario, roster, 0.0, t0 + 1h), "");
}

}  // namespace
}  // namespace cosim

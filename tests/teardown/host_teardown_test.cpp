// A ParticipantHost destroyed while step samples keep arriving (issue 18): its readers'
// data callbacks write into its input ports, so the readers must be gone before anything
// they write into. Built and run under AddressSanitizer by deploy/run-asan.sh (in CI),
// where a callback touching freed memory is a crash; in the normal build it checks that
// nothing hangs or throws.
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "cosim/dds.hpp"
#include "cosim/host.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"
#include "bench/flooder.hpp"

namespace cosim {
namespace {

TEST(HostTeardown, DestroyingAHostWhileSamplesArriveIsSafe) {
  const Scenario scenario = load_scenario(COSIM_SOURCE_DIR "/configs/paper/flat.yaml");
  constexpr int kDomain = 77;
  // The outsider lives in this process, but its samples must travel as another process's
  // do: Fast DDS 2.9's intraprocess delivery has a race of its own when a local reader is
  // deleted while a local KEEP_LAST writer writes (a pure virtual call in
  // StatefulWriter::intraprocess_gap), which no run has: its participants are processes.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  // An outsider that never waits for its readers, writing as fast as it can.
  Flooder outsider(kDomain, 0, run_partitions("teardown", false));
  auto* writer = &outsider.writer();
  for (int round = 0; round < 20; ++round) {
    // The port outlives the host, as in every participant.
    InputPort<VehicleKinematics> port("vehicle_kinematics", 200'000'000, scenario.vehicle_ids);
    HostOptions options;
    options.domain_id = kDomain;
    options.run_id = "teardown";
    auto host = std::make_unique<ParticipantHost>(scenario, options, "motor", "motor");
    const auto before = writer->matched_participants();
    host->input(port);
    // Until the outsider matches a reader of a participant it did not know (this host's):
    // from then on samples keep arriving (bounded).
    const auto matched_new = [&] {
      for (const auto& [prefix, count] : writer->matched_participants())
        if (before.count(prefix) == 0) return true;
      return false;
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!matched_new() && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
    ASSERT_TRUE(matched_new()) << "round " << round;
    const long long at = outsider.written();
    while (outsider.written() < at + 100) std::this_thread::yield();  // samples are in flight
    host.reset();
  }
  EXPECT_GT(outsider.written(), 2000);
}

}  // namespace
}  // namespace cosim

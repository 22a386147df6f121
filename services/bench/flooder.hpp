#pragma once
// An outsider on a DDS domain that floods vehicle_kinematics for vehicle ev1 from a thread
// of its own, with a reliable KEEP_LAST writer (it never waits for its readers), until it
// is destroyed. Samples for steps 0 .. 99 of a 200 ms producer, over and over. Used by
// cosim-bench's flood part and by the tests of a flooded run and of a host's teardown.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cosim/dds.hpp"
#include "cosim/topics.hpp"

namespace cosim {

class Flooder {
 public:
  /// `pause_every`: after that many samples it sleeps 1 ms, which caps its rate (0: as
  /// fast as it can); `partitions`: where it writes (a run's: run_partitions).
  Flooder(int domain, int pause_every = 0, const std::vector<std::string>& partitions = {})
      : dds_(domain, "flooder", {}, {}, partitions),
        writer_(dds_.writer<VehicleKinematics>(QosKind::status)) {
    thread_ = std::thread([this, pause_every] {
      VehicleKinematics k;
      k.vehicle_id("ev1");
      k.velocity_mps(1e6);
      for (std::uint64_t n = 0; !stop_.load(); ++n) {
        k.step(n % 100);
        k.sim_time_ns(static_cast<std::int64_t>(n % 100) * 200'000'000);
        writer_->write(k);
        written_.fetch_add(1);
        if (pause_every > 0 && n % static_cast<std::uint64_t>(pause_every) == 0)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));  // its rate, not a wait
      }
    });
  }
  ~Flooder() {
    stop_ = true;
    thread_.join();
  }
  Flooder(const Flooder&) = delete;
  Flooder& operator=(const Flooder&) = delete;

  long long written() const { return written_.load(); }
  DdsWriter<VehicleKinematics>& writer() { return *writer_; }
  std::string guid_prefix() const { return dds_.guid_prefix(); }

 private:
  DdsParticipant dds_;
  std::unique_ptr<DdsWriter<VehicleKinematics>> writer_;
  std::atomic<bool> stop_{false};
  std::atomic<long long> written_{0};
  std::thread thread_;
};

}  // namespace cosim

#include "status_report.hpp"

namespace cosim::testing {

std::unique_ptr<DdsWriter<ParticipantStatus>> report_status(
    DdsParticipant& dds, const std::string& run_id, const std::string& name, ParticipantState state,
    long long last_step, long long period_ns) {
  auto writer = dds.writer<ParticipantStatus>(QosKind::status, kParticipantStatusTopic);
  ParticipantStatus s;
  s.run_id(run_id);
  s.name(name);
  s.role(name);
  s.state(static_cast<std::int32_t>(state));
  s.period_ns(period_ns);
  s.last_step(last_step);
  s.last_sim_time_ns(last_step < 0 ? -1 : last_step * period_ns);
  writer->write(s);
  return writer;
}

}  // namespace cosim::testing

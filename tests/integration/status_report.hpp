#pragma once
// A participant_status report written by a test, standing in for a participant.
#include <memory>
#include <string>

#include "cosim/dds.hpp"

namespace cosim::testing {

/// Makes `dds` report itself, as a service's status writer would, as participant `name` (of
/// that role too) of the run `run_id`, in `state`, with steps 0 .. `last_step` of
/// `period_ns` done (-1: none yet); returns the writer, which keeps the report alive.
std::unique_ptr<DdsWriter<ParticipantStatus>> report_status(
    DdsParticipant& dds, const std::string& run_id, const std::string& name, ParticipantState state,
    long long last_step, long long period_ns);

}  // namespace cosim::testing

#include "cosim/topics.hpp"

namespace cosim {

std::string_view to_string(ParticipantState state) {
  switch (state) {
    case ParticipantState::joining:
      return "joining";
    case ParticipantState::ready:
      return "ready";
    case ParticipantState::running:
      return "running";
    case ParticipantState::finished:
      return "finished";
    case ParticipantState::finished_early:
      return "finished_early";
    case ParticipantState::committed:
      return "committed";
    case ParticipantState::failed:
      return "failed";
    case ParticipantState::exited:
      return "exited";
  }
  return "unknown";
}

}  // namespace cosim

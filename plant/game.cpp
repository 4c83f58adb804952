#include "plant/game.hpp"

namespace tdswitch::plant {

std::string_view outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kRunning: return "running";
    case Outcome::kSuccess: return "success";
    case Outcome::kAlone: return "alone";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kInvaderWin: return "invader_win";
    case Outcome::kDefenderWin: return "defender_win";
    case Outcome::kFailure: return "failure";
  }
  return "unknown";
}

}  // namespace tdswitch::plant

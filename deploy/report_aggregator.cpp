#include "deploy/report_aggregator.hpp"

#include <algorithm>
#include <cmath>

namespace tdswitch::deploy {

ReportAggregator::ReportAggregator(std::vector<std::string> served, std::vector<std::string> known)
    : served_(std::move(served)), known_(known.empty() ? served_ : std::move(known)) {}

bool ReportAggregator::add(const std::string& agent, int episode, const facl::TdSummary& td, std::int64_t steps) {
  const auto it = std::find(served_.begin(), served_.end(), agent);
  if (it == served_.end()) {
    if (std::find(known_.begin(), known_.end(), agent) == known_.end()) ++drops_.unknown_agent;
    return false;  // another switch's agent
  }
  if (!std::isfinite(td.mean) || !std::isfinite(td.std) || td.std < 0.0 || td.count < 0 || steps < 0 ||
      td.count > steps) {
    ++drops_.invalid;  // never fed to the switch: a NaN would end it, an absurd value would steer it
    return false;
  }
  if (episode >= next_ + kWindow) {
    ++drops_.future;  // beyond any report the plant can have asked for yet: refused, and kept nowhere
    return false;
  }
  if (episode < next_) {
    ++drops_.stale;
    return false;
  }
  auto& slot = reports_[episode];
  slot.resize(served_.size());
  auto& mine = slot[static_cast<std::size_t>(it - served_.begin())];
  if (mine) {
    ++drops_.duplicate;
    return false;
  }
  mine = td;
  return true;
}

std::optional<std::vector<facl::TdSummary>> ReportAggregator::take_complete() {
  const auto it = reports_.find(next_);
  if (it == reports_.end() ||
      !std::all_of(it->second.begin(), it->second.end(), [](const auto& t) { return t.has_value(); }))
    return std::nullopt;
  std::vector<facl::TdSummary> td;
  td.reserve(served_.size());
  for (const auto& t : it->second) td.push_back(*t);
  reports_.erase(it);
  ++next_;
  return td;
}

}  // namespace tdswitch::deploy

#include "deploy/report_aggregator.hpp"

#include <algorithm>
#include <cmath>

namespace tdswitch::deploy {

ReportAggregator::ReportAggregator(std::vector<std::string> served, std::vector<std::string> known, bool with_results)
    : served_(std::move(served)),
      known_(known.empty() ? served_ : std::move(known)),
      with_results_(with_results),
      success_(served_.size(), 1) {}

template <class Slot>
Slot* ReportAggregator::slot_of(std::map<int, std::vector<Slot>>& by_episode, const std::string& agent, int episode) {
  if (episode >= next_ + kWindow) {
    ++drops_.future;  // beyond any sample the plant can have asked for yet: refused, and kept nowhere
    return nullptr;
  }
  if (episode < next_) {
    ++drops_.stale;
    return nullptr;
  }
  auto& slots = by_episode[episode];
  slots.resize(served_.size());
  const auto it = std::find(served_.begin(), served_.end(), agent);
  Slot& mine = slots[static_cast<std::size_t>(it - served_.begin())];
  if (mine) {
    ++drops_.duplicate;
    return nullptr;
  }
  return &mine;
}

bool ReportAggregator::add(const std::string& agent, int episode, const facl::TdSummary& td, std::int64_t steps) {
  if (std::find(served_.begin(), served_.end(), agent) == served_.end()) {
    if (std::find(known_.begin(), known_.end(), agent) == known_.end()) ++drops_.unknown_agent;
    return false;  // another switch's agent
  }
  if (!std::isfinite(td.mean) || !std::isfinite(td.std) || td.std < 0.0 || td.count < 0 || steps < 0 ||
      td.count > steps) {
    ++drops_.invalid;  // never fed to the switch: a NaN would end it, an absurd value would steer it
    return false;
  }
  auto* slot = slot_of(reports_, agent, episode);
  if (slot == nullptr) return false;
  *slot = td;
  return true;
}

bool ReportAggregator::add_result(const std::string& agent, int episode, bool success) {
  if (std::find(served_.begin(), served_.end(), agent) == served_.end()) {
    if (std::find(known_.begin(), known_.end(), agent) == known_.end()) ++drops_.unknown_agent;
    return false;
  }
  auto* slot = slot_of(results_, agent, episode);
  if (slot == nullptr) return false;
  *slot = success;
  return true;
}

std::optional<std::vector<facl::TdSummary>> ReportAggregator::take_complete() {
  const auto all_in = [](const auto& slots) {
    return std::all_of(slots.begin(), slots.end(), [](const auto& t) { return t.has_value(); });
  };
  const auto it = reports_.find(next_);
  if (it == reports_.end() || !all_in(it->second)) return std::nullopt;
  if (with_results_) {
    const auto r = results_.find(next_);
    if (r == results_.end() || !all_in(r->second)) return std::nullopt;
    for (std::size_t a = 0; a < served_.size(); ++a) success_[a] = *r->second[a] ? 1 : 0;
    results_.erase(r);
  }
  std::vector<facl::TdSummary> td;
  td.reserve(served_.size());
  for (const auto& t : it->second) td.push_back(*t);
  reports_.erase(it);
  ++next_;
  return td;
}

}  // namespace tdswitch::deploy

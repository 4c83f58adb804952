#pragma once
// The environment of a game (hallway: mass, friction; territory: speed, L): named parameters in the
// game's order. Part of the driver's vocabulary because EpisodeStart carries it to every node; the
// schedule of its changes is the plant's (plant/environment.hpp).
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tdswitch::msg {

// Small (2-4 entries): looked up once per episode, so a linear search is the fastest and simplest.
class Environment final {
 public:
  Environment() = default;
  explicit Environment(std::vector<std::pair<std::string, double>> values) : values_(std::move(values)) {}

  double get(const std::string& name) const {  // throws std::out_of_range naming it
    for (const auto& [k, v] : values_)
      if (k == name) return v;
    throw std::out_of_range("environment has no parameter '" + name + "'");
  }
  void set(const std::string& name, double value) {  // throws std::out_of_range naming it
    for (auto& [k, v] : values_)
      if (k == name) {
        v = value;
        return;
      }
    throw std::out_of_range("environment has no parameter '" + name + "'");
  }
  const std::vector<std::pair<std::string, double>>& values() const { return values_; }
  bool operator==(const Environment&) const = default;

 private:
  std::vector<std::pair<std::string, double>> values_;
};

}  // namespace tdswitch::msg

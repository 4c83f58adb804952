#pragma once
// For tests only: evaluates an exported FLL with fuzzylite next to our sparse inference on the same
// inputs (random inside the ranges, the ends, beyond them, and every rule's centre point).
#include <fl/Headers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "facl/policy_file.hpp"
#include "facl/random.hpp"
#include "facl/rule_base.hpp"

namespace tdswitch::facl::testing {

// fuzzylite's global comparison tolerance, set for a scope. 0 makes fuzzylite compare exactly, so
// that it computes the same formulas as we do and differs only by rounding (see fll_export.hpp).
class MachepsScope {
 public:
  explicit MachepsScope(fl::scalar eps) : saved_(fl::fuzzylite::macheps()) { fl::fuzzylite::setMachEps(eps); }
  ~MachepsScope() { fl::fuzzylite::setMachEps(saved_); }
  MachepsScope(const MachepsScope&) = delete;
  MachepsScope& operator=(const MachepsScope&) = delete;

 private:
  fl::scalar saved_;
};

inline std::unique_ptr<fl::Engine> load_fll(const std::string& fll) {
  std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(fll));
  std::string status;
  if (!engine->isReady(&status)) throw std::runtime_error("fuzzylite: engine not ready: " + status);
  return engine;
}

inline double fuzzylite_output(fl::Engine& engine, const std::vector<double>& x) {
  for (size_t i = 0; i < x.size(); ++i) engine.getInputVariable(i)->setValue(x[i]);
  engine.process();
  return engine.getOutputVariable(0)->getValue();
}

inline double sparse_output(const facl::RuleBase& rules, const facl::PolicyEntry& entry, const std::vector<double>& x) {
  facl::Firing f;
  rules.fire(x, f);
  return facl::evaluate(entry.params, f);
}

// `random_count` uniform inputs inside the ranges, then the corners and points on, just inside and
// beyond each end (one input at a time, the others at random).
inline std::vector<std::vector<double>> sample_inputs(const facl::PolicyEntry& entry, int random_count,
                                                      std::uint64_t seed) {
  facl::Rng rng(seed);
  const auto random_point = [&] {
    std::vector<double> x;
    for (const auto& p : entry.inputs) x.push_back(std::uniform_real_distribution<double>(p.lo(), p.hi())(rng));
    return x;
  };
  std::vector<std::vector<double>> points;
  for (int j = 0; j < random_count; ++j) points.push_back(random_point());
  std::vector<double> low, high;
  for (const auto& p : entry.inputs) {
    low.push_back(p.lo());
    high.push_back(p.hi());
  }
  points.push_back(low);
  points.push_back(high);
  for (size_t i = 0; i < entry.inputs.size(); ++i) {
    const auto& p = entry.inputs[i];
    const double span = p.hi() - p.lo();
    for (double v : {p.lo(), p.hi(), std::nextafter(p.lo(), p.hi()), std::nextafter(p.hi(), p.lo()),
                     p.lo() - 1e-12 * span, p.hi() + 1e-12 * span, p.lo() - span, p.hi() + 3 * span,
                     -1e300, 1e300}) {
      auto x = random_point();
      x[i] = v;
      points.push_back(x);
    }
  }
  return points;
}

// The input at which rule l alone fires fully: each input on the centre of its membership function.
inline std::vector<double> rule_centre(const facl::PolicyEntry& entry, int l) {
  std::vector<double> x;
  for (const auto& p : entry.inputs) {
    const int k = l % p.count();
    l /= p.count();
    x.push_back(k == 0 ? p.lo() : (k == p.count() - 1 ? p.hi() : p.centre(k)));
  }
  return x;
}

}  // namespace tdswitch::facl::testing

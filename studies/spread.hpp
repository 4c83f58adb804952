#pragma once
// Mean, sample standard deviation and range of a list of results, for the evaluation tables.
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

namespace tdswitch::studies {

struct Spread {
  double mean = 0, std = 0, min = 0, max = 0;
  int n = 0;
};

inline Spread spread(const std::vector<double>& v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(s.std / (s.n - 1)) : 0.0;
  return s;
}

inline nlohmann::json to_json(const Spread& s) {
  return {{"mean", s.mean}, {"std", s.std}, {"min", s.min}, {"max", s.max}, {"n", s.n}};
}

}  // namespace tdswitch::studies

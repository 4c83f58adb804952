#pragma once
// The number formats of the reproduction's report (studies/reproduce_report*.cpp).
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fmt/format.h>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/spread.hpp"

namespace tdswitch::studies::report_format {

inline nlohmann::json spread_json(const std::vector<double>& v) { return to_json(spread(v)); }

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// "mean (sd)" in format `f`, "-" for no values.
inline std::string ms(const std::vector<double>& v, const char* f = "{:.3f}") {
  if (v.empty()) return "-";
  const Spread s = spread(v);
  return fmt::format(fmt::runtime(std::string(f) + " (" + f + ")"), s.mean, s.std);
}

// "mean (sd std, min-max)" of a Spread's JSON, times `scale`; "-" for none.
inline std::string ms_json(const nlohmann::json& s, const char* f = "{:.3f}", double scale = 1) {
  if (s.is_null() || s["n"].get<int>() == 0) return "-";
  return fmt::format(fmt::runtime(std::string(f) + " (sd " + f + ", " + f + "-" + f + ")"), scale * s["mean"].get<double>(),
                     scale * s["std"].get<double>(), scale * s["min"].get<double>(), scale * s["max"].get<double>());
}

inline std::string join(const std::vector<std::int64_t>& v) { return fmt::format("{}", fmt::join(v, ",")); }

// `p` relative to `base`, with forward slashes: the report's links work from its folder.
inline std::string rel(const std::filesystem::path& p, const std::filesystem::path& base) {
  return p.lexically_relative(base).generic_string();
}

}  // namespace tdswitch::studies::report_format

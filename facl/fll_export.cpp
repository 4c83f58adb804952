#include "facl/fll_export.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

namespace tdswitch::facl {
namespace {

// Shortest text that parses back to the same double (fuzzylite reads numbers with operator>>).
void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// FLL names are single tokens; keep letters, digits and '_' so that fuzzylite's name check keeps
// the name as written.
std::string fll_name(const std::string& s, const std::string& fallback) {
  std::string name;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    name += ok ? c : '_';
  }
  return name.empty() ? fallback : name;
}

std::string entry_list(const facl::PolicyFile& file) {
  std::string names;
  for (const auto& e : file.entries) names += (names.empty() ? "" : ", ") + e.name;
  return names;
}

// The vertices c_0..c_K-1 of one partition, with the ends exactly lo and hi: the clamp's bounds.
std::vector<double> vertices(const facl::FuzzyPartition& p) {
  std::vector<double> c(p.count());
  for (int k = 0; k < p.count(); ++k) c[k] = p.centre(k);
  c.front() = p.lo();
  c.back() = p.hi();
  return c;
}

}  // namespace

const facl::PolicyEntry& select_entry(const facl::PolicyFile& file, const std::string& name,
                                      const std::string& source) {
  if (file.entries.empty()) throw facl::PolicyFileError("policy file " + source + " has no entries");
  if (name.empty()) {
    if (file.entries.size() == 1) return file.entries.front();
    throw facl::PolicyFileError("policy file " + source + " has " + std::to_string(file.entries.size()) +
                                " entries (" + entry_list(file) + "): choose one with --entry");
  }
  for (const auto& e : file.entries)
    if (e.name == name) return e;
  throw facl::PolicyFileError("policy file " + source + ": no entry '" + name + "'; its entries are " +
                              entry_list(file));
}

std::string to_fll(const facl::PolicyEntry& entry, const std::string& description) {
  const int n = static_cast<int>(entry.inputs.size());
  const auto rules = entry.params.size();
  std::int64_t expected = 1;
  for (const auto& p : entry.inputs) expected *= p.count();
  if (n == 0 || rules != expected)
    throw facl::PolicyFileError("entry '" + entry.name + "' has " + std::to_string(rules) + " parameters for " +
                                std::to_string(expected) + " rules over " + std::to_string(n) + " inputs");
  std::string out;
  out.reserve(static_cast<size_t>(rules) * (24 + 12 * n) + 4096);

  out += "Engine: " + fll_name(entry.name, "policy") + "\n";
  std::string one_line = description;
  std::replace(one_line.begin(), one_line.end(), '\n', ' ');
  if (!one_line.empty()) out += "  description: " + one_line + "\n";

  for (int i = 0; i < n; ++i) {
    const auto& p = entry.inputs[i];
    const auto c = vertices(p);
    const int last = p.count() - 1;
    out += "InputVariable: x" + std::to_string(i) + "\n  enabled: true\n  range: ";
    append_number(out, p.lo());
    out += ' ';
    append_number(out, p.hi());
    out += "\n  lock-range: true\n";
    for (int k = 0; k <= last; ++k) {
      out += "  term: m" + std::to_string(k);
      if (k == 0 || k == last) {
        // A Ramp from 0 at the neighbouring centre to 1 at the end: the end triangle after the clamp.
        out += " Ramp ";
        append_number(out, k == 0 ? c[1] : c[last - 1]);
        out += ' ';
        append_number(out, c[k]);
      } else {
        out += " Triangle ";
        append_number(out, c[k - 1]);
        out += ' ';
        append_number(out, c[k]);
        out += ' ';
        append_number(out, c[k + 1]);
      }
      out += '\n';
    }
  }

  const std::string output = fll_name(entry.name.substr(entry.name.find_last_of('/') + 1), "y");
  out += "OutputVariable: " + output + "\n  enabled: true\n  range: ";
  // The range only documents the weights: with lock-range false fuzzylite never clamps the output.
  append_number(out, rules ? entry.params.minCoeff() : 0.0);
  out += ' ';
  append_number(out, rules ? entry.params.maxCoeff() : 0.0);
  out += "\n  lock-range: false\n  aggregation: none\n  defuzzifier: WeightedAverage TakagiSugeno\n"
         "  default: nan\n  lock-previous: false\n";
  for (Eigen::Index l = 0; l < rules; ++l) {
    out += "  term: r" + std::to_string(l) + " Constant ";
    append_number(out, entry.params[l]);
    out += '\n';
  }

  out += "RuleBlock: rules\n  enabled: true\n  conjunction: AlgebraicProduct\n  disjunction: none\n"
         "  implication: none\n  activation: General\n";
  // Decode l mixed-radix, first input fastest, as RuleBase numbers its rules.
  std::vector<int> k(n, 0);
  for (Eigen::Index l = 0; l < rules; ++l) {
    out += "  rule: if";
    for (int i = 0; i < n; ++i) {
      out += (i ? " and x" : " x") + std::to_string(i) + " is m" + std::to_string(k[i]);
    }
    out += " then " + output + " is r" + std::to_string(l) + "\n";
    for (int i = 0; i < n && ++k[i] == entry.inputs[i].count(); ++i) k[i] = 0;
  }
  return out;
}

}  // namespace tdswitch::facl

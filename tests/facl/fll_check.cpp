// For the CLI test of `tdswitch export --fll`: loads an exported FLL with fuzzylite and compares it
// with our sparse inference of the policy file's entry, on random inputs, the edges of the ranges
// and every rule's centre. Usage: fll_check POLICY_FILE ENTRY FLL_FILE. Exit 0 if all agree to
// 1e-9, 1 otherwise, 2 on bad input.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "facl/fll_export.hpp"
#include "fll_reference.hpp"

int main(int argc, char** argv) {
  using namespace tdswitch;
  if (argc != 4) {
    std::fprintf(stderr, "usage: fll_check POLICY_FILE ENTRY FLL_FILE\n");
    return 2;
  }
  try {
    const auto file = facl::read_policy_file(argv[1]);
    const auto& entry = facl::select_entry(file, argv[2], argv[1]);
    std::ifstream in(argv[3]);
    if (!in) throw std::runtime_error(std::string("cannot open ") + argv[3]);
    const std::string fll((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto engine = facl::testing::load_fll(fll);
    const facl::RuleBase rules(entry.inputs);
    facl::testing::MachepsScope exact(0.0);
    auto points = facl::testing::sample_inputs(entry, 1000, 21);
    for (int l = 0; l < rules.rule_count(); ++l) points.push_back(facl::testing::rule_centre(entry, l));
    double worst = 0.0;
    for (const auto& x : points) {
      const double d = std::fabs(facl::testing::fuzzylite_output(*engine, x) -
                                 facl::testing::sparse_output(rules, entry, x));
      worst = std::isnan(d) ? INFINITY : std::fmax(worst, d);
    }
    std::printf("fll_check: %zu inputs, %d rules, worst difference %.3g\n", points.size(), rules.rule_count(), worst);
    return worst <= 1e-9 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fll_check: %s\n", e.what());
    return 2;
  }
}

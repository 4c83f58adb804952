#pragma once
// Export of one fuzzy system of a policy file (an actor or a critic) to fuzzylite's FLL language
// (fuzzylite 6), so that fuzzylite evaluates the same Takagi-Sugeno inference as RuleBase::fire +
// evaluate (docs/design.md 1.2-1.3, (1) and (3)):
//
//   InputVariable x<i>: range [lo_i, hi_i], lock-range true (our partition clamps the input), terms
//     m0 = Ramp(c_1, c_0)                      left shoulder: 1 at and below lo
//     m<k> = Triangle(c_k-1, c_k, c_k+1)       0 < k < K-1
//     m<K-1> = Ramp(c_K-2, c_K-1)              right shoulder: 1 at and above hi
//   with c_k = FuzzyPartition::centre(k), c_0 = lo and c_K-1 = hi exactly. The shoulders reproduce
//   the clamp even if a user turns lock-range off.
//   OutputVariable y (named after the entry's last part, e.g. "actor"): one Constant term
//     r<l> = params[l] per rule, WeightedAverage TakagiSugeno.
//   RuleBlock: conjunction AlgebraicProduct (the product of (3)), rule l in RuleBase's order
//     l = k_0 + K_0 (k_1 + K_1 (k_2 + ...)):  if x0 is m<k_0> and x1 is m<k_1> ... then y is r<l>.
//   WeightedAverage divides by the sum of activations, which is 1 for our partitions: (3) exactly.
//
// Numbers are written in the shortest form that reads back to the same double.
//
// fuzzylite compares with a tolerance, fl::fuzzylite::macheps() (1e-6 by default): a rule whose
// activation is within it of 0 is not triggered at all (dropped from both sums of WeightedAverage),
// and an input within it of a vertex is treated as on the vertex. At the default this changes the
// output by up to about 1e-6 times the spread of the weights; fl::fuzzylite::setMachEps(0) before
// evaluating gives agreement to rounding (about 1e-15). A rule with activation 0 contributes
// nothing in either system. If no rule fires fuzzylite returns the output's default (nan); with
// the shoulders and lock-range that cannot happen (some rule always fires with >= 2^-n).
#include <string>

#include "facl/policy_file.hpp"

namespace tdswitch::facl {

// The entry named `name`, or the only entry when `name` is empty. Throws facl::PolicyFileError
// naming `source` and the file's entries when the name is unknown, or empty with several entries.
const facl::PolicyEntry& select_entry(const facl::PolicyFile& file, const std::string& name,
                                      const std::string& source);

// The FLL text of `entry`; `description` goes into the engine's description (one line).
std::string to_fll(const facl::PolicyEntry& entry, const std::string& description);

}  // namespace tdswitch::facl

#pragma once
// What a deployed node sets for the whole process before its first participant (Cyclone's and Fast
// DDS' threads inherit it), each step called by name in the node's main: --cpus and --sched.
// Without DDS (the Fast DDS controller uses it too).
#include <string>

#include "runtime/cpu_affinity.hpp"

namespace tdswitch::launch {

// Pins the process to the CPUs of `cpus` (e.g. "1" or "0,2-3"); empty: not pinned.
inline void pin_cpus(const std::string& cpus) {
  if (!cpus.empty()) runtime::pin_process_to(runtime::parse_cpu_list(cpus));
}

// --sched: "batch", "normal", or "auto" (SCHED_BATCH in lockstep, normal in real time).
inline void apply_scheduling(const std::string& sched, bool realtime) {
  if (sched == "batch" || (sched == "auto" && !realtime)) runtime::use_batch_scheduling();
}

}  // namespace tdswitch::launch

#pragma once
// CPU affinity of a deployed node (`--cpus`). On this project's 2-vCPU VMs a vCPU can stall for
// 10-20 ms while the other runs: a controller frozen on one vCPU then misses the plant's 10 ms
// deadline. With the whole deployment on one CPU a stall freezes the plant too, so it shows as the
// plant's own lateness, and two 60 s hallway runs had zero misses (README, "Real time").
#include <chrono>
#include <string>
#include <vector>

namespace tdswitch::runtime {

// "0", "0,2", "1-3", "0,2-3": the CPUs named, ascending, without repeats. Throws
// std::invalid_argument naming the bad part.
std::vector<int> parse_cpu_list(const std::string& text);
std::string format_cpu_list(const std::vector<int>& cpus);

// The CPUs this process may run on (sched_getaffinity).
std::vector<int> allowed_cpus();

// SCHED_BATCH for the calling thread and every thread created after it (Cyclone's). In lockstep a
// node only answers its peer: a woken batch task does not preempt the running one, so on one CPU
// the plant writes every agent's observation before any controller runs, and an exchange costs
// about 5 context switches instead of 9 (docs/results/speed.md). Throws naming the error.
void use_batch_scheduling();

// Pins the calling process (every thread created after this) to `cpus`. Throws
// std::runtime_error naming the CPUs when the kernel refuses (e.g. a CPU that is not online).
void pin_process_to(const std::vector<int>& cpus);

// What `--cpus auto` decides a lockstep placement by (issue 23): an exchange is a chain of
// blocking hand-offs between processes, and whether those are cheaper as context switches on one
// CPU or as wake-ups across CPUs depends on the host (pinned was faster on the host of round 3,
// not pinned on this VM). So it is measured: round trips per second of one byte over a pipe pair
// between this process and a forked child, both pinned to `cpu`, then both on `spread`, in
// `slices` alternated slices of `slice` each (a noisy neighbour then hits both); the medians.
// Fork before any DDS participant exists (a child must not inherit DDS threads). Restores this
// process's affinity. Throws std::runtime_error naming the failed call.
struct PlacementProbe {
  double pinned_per_s = 0;
  double spread_per_s = 0;
};
PlacementProbe probe_placement(int cpu, const std::vector<int>& spread, std::chrono::milliseconds slice, int slices);

}  // namespace tdswitch::runtime

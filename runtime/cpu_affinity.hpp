#pragma once
// CPU affinity of a deployed node (`--cpus`). On this project's 2-vCPU VMs a vCPU can stall for
// 10-20 ms while the other runs: a controller frozen on one vCPU then misses the plant's 10 ms
// deadline. With the whole deployment on one CPU a stall freezes the plant too, so it shows as the
// plant's own lateness, and two 60 s hallway runs had zero misses (docs/results/speed.md, "Real time").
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

// Moves every thread of a running process `pid` to `cpus` (threads it creates later inherit from
// their creator). For `--cpus auto` in lockstep, which tries both placements on the running nodes
// (launch/launcher.cpp). False when the process is gone; throws std::runtime_error naming the thread
// when the kernel refuses.
bool pin_threads_of(int pid, const std::vector<int>& cpus);

}  // namespace tdswitch::runtime

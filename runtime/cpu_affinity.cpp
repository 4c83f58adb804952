#include "runtime/cpu_affinity.hpp"

#include <sched.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <cstdlib>
#include <filesystem>

namespace tdswitch::runtime {
namespace {

int parse_cpu(const std::string& part, const std::string& whole) {
  if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos || part.size() > 4)
    throw std::invalid_argument("--cpus '" + whole + "': '" + part + "' is not a CPU number");
  const int cpu = std::stoi(part);
  if (cpu >= CPU_SETSIZE)
    throw std::invalid_argument("--cpus '" + whole + "': CPU " + part + " is beyond " + std::to_string(CPU_SETSIZE - 1));
  return cpu;
}

}  // namespace

std::vector<int> parse_cpu_list(const std::string& text) {
  if (text.empty()) throw std::invalid_argument("--cpus: empty CPU list (give e.g. 1 or 0,2-3)");
  std::vector<int> cpus;
  size_t begin = 0;
  while (begin <= text.size()) {
    const size_t end = std::min(text.find(',', begin), text.size());
    const std::string part = text.substr(begin, end - begin);
    const size_t dash = part.find('-');
    if (dash == std::string::npos) {
      cpus.push_back(parse_cpu(part, text));
    } else {
      const int first = parse_cpu(part.substr(0, dash), text);
      const int last = parse_cpu(part.substr(dash + 1), text);
      if (last < first) throw std::invalid_argument("--cpus '" + text + "': range '" + part + "' runs backwards");
      for (int c = first; c <= last; ++c) cpus.push_back(c);
    }
    begin = end + 1;
  }
  std::sort(cpus.begin(), cpus.end());
  cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
  return cpus;
}

std::string format_cpu_list(const std::vector<int>& cpus) {
  std::string s;
  for (const int c : cpus) {
    if (!s.empty()) s += ',';
    s += std::to_string(c);
  }
  return s;
}

std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0)
    throw std::runtime_error(std::string("sched_getaffinity: ") + std::strerror(errno));
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

void use_batch_scheduling() {
  const sched_param param{};
  if (sched_setscheduler(0, SCHED_BATCH, &param) != 0)
    throw std::runtime_error(std::string("cannot use SCHED_BATCH: ") + std::strerror(errno));
}

void pin_process_to(const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int c : cpus) CPU_SET(c, &set);
  if (cpus.empty() || sched_setaffinity(0, sizeof set, &set) != 0)
    throw std::runtime_error("cannot pin to CPUs " + format_cpu_list(cpus) + ": " +
                             (cpus.empty() ? std::string("none given") : std::strerror(errno)) +
                             " (this process may use " + format_cpu_list(allowed_cpus()) + ")");
}

bool pin_threads_of(int pid, const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int c : cpus) CPU_SET(c, &set);
  std::error_code ec;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  std::filesystem::directory_iterator it(tasks, ec);
  if (ec) return false;
  for (const auto& entry : it) {
    const int tid = std::atoi(entry.path().filename().c_str());
    // A thread that ended meanwhile is fine (ESRCH); any other refusal is not.
    if (tid > 0 && sched_setaffinity(tid, sizeof set, &set) != 0 && errno != ESRCH)
      throw std::runtime_error("cannot move thread " + std::to_string(tid) + " of process " + std::to_string(pid) +
                               " to CPUs " + format_cpu_list(cpus) + ": " + std::strerror(errno));
  }
  return true;
}

}  // namespace tdswitch::runtime

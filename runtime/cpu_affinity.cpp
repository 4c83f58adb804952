#include "runtime/cpu_affinity.hpp"

#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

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

namespace {

cpu_set_t cpu_set_of(const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int c : cpus) CPU_SET(c, &set);
  return set;
}

void set_affinity(pid_t pid, const cpu_set_t& set, const char* what) {
  if (sched_setaffinity(pid, sizeof set, &set) != 0)
    throw std::system_error(errno, std::generic_category(), std::string("probe_placement: sched_setaffinity (") + what + ")");
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

}  // namespace

PlacementProbe probe_placement(int cpu, const std::vector<int>& spread, std::chrono::milliseconds slice, int slices) {
  int there[2], back[2];
  if (pipe(there) != 0 || pipe(back) != 0) throw std::system_error(errno, std::generic_category(), "probe_placement: pipe");
  cpu_set_t before;
  sched_getaffinity(0, sizeof before, &before);
  const pid_t child = fork();
  if (child < 0) throw std::system_error(errno, std::generic_category(), "probe_placement: fork");
  if (child == 0) {  // echoes until its pipe closes; async-signal-safe calls only
    close(there[1]);  // else its own copy keeps the pipe open after the parent closes it
    close(back[0]);
    char b;
    while (read(there[0], &b, 1) == 1 && write(back[1], &b, 1) == 1) {
    }
    _exit(0);
  }
  close(there[0]);
  close(back[1]);
  const auto cleanup = [&] {
    close(there[1]);  // the child's read returns 0
    close(back[0]);
    int status = 0;
    while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    sched_setaffinity(0, sizeof before, &before);
  };
  std::vector<double> pinned, free;
  try {
    const cpu_set_t one = cpu_set_of({cpu}), all = cpu_set_of(spread);
    for (int i = 0; i < 2 * slices; ++i) {
      const cpu_set_t& set = i % 2 == 0 ? one : all;
      set_affinity(0, set, "this process");
      set_affinity(child, set, "the echo process");
      const auto start = std::chrono::steady_clock::now();
      auto now = start;
      long n = 0;
      char b = 'x';
      while (now - start < slice) {
        if (write(there[1], &b, 1) != 1 || read(back[0], &b, 1) != 1)
          throw std::system_error(errno, std::generic_category(), "probe_placement: the echo process");
        ++n;
        if (n % 64 == 0) now = std::chrono::steady_clock::now();
      }
      now = std::chrono::steady_clock::now();
      (i % 2 == 0 ? pinned : free).push_back(n / std::chrono::duration<double>(now - start).count());
    }
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
  return {median_of(pinned), median_of(free)};
}

}  // namespace tdswitch::runtime

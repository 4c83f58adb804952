#pragma once
// `tdswitch-monitor serve`: an HTTP server (cpp-httplib) for one page that draws the runs live (by
// Server-Sent Events from monitor/live_feed) and recorded ones (--runs DIR, monitor/recorded_runs).
// Read-only: GET and HEAD only; it serves its page, its scripts (dygraphs from Debian's
// libjs-dygraphs) and, with --runs, the files of run folders under DIR. It binds 127.0.0.1 unless
// told otherwise, and another address needs a token, which every request must then carry (header
// "Authorization: Bearer T" or the query "?token=T"; 401 without).
#include <cstddef>
#include <string>

#include "monitor/commands.hpp"

namespace tdswitch::monitor {

struct ServeOptions {
  int port = 8080;
  std::string bind = "127.0.0.1";
  std::string token;       // empty: none (loopback only)
  std::string runs;        // empty: no recorded runs
  std::size_t max_streams = 8;  // live streams at once; each holds a worker, one more is a 503
  std::string dygraphs = "/usr/share/javascript/dygraphs";
};

// Why `options` cannot serve (an address that is not loopback without a token, ...); empty if fine.
std::string serve_refusal(const ServeOptions& options);

// Serves until Ctrl-C; prints "serving http://ADDR:PORT/" on stderr once listening. Exit code as
// the other commands (2: bad options, 1: cannot listen).
int serve_command(const CommonOptions& common, const ServeOptions& options);

}  // namespace tdswitch::monitor

#pragma once
// Samples bound to their sender (issue 13): a receiver accepts a topic's samples only from a writer
// of the participant that holds the sender's role in the run ("plant", "controller/<agent>",
// "switch/<unit>"). The sample info's publication_handle names the writer; its participant is
// looked up once (dds_get_matched_publication_data) and its role in the discovery barrier. The
// first participant seen with the role is bound to it: a second participant claiming the same
// role later is refused, and so is a writer of any other role (e.g. a rogue with a participant of
// its own in the partition). Without DDS Security this stops every participant that does not forge
// a DDS GUID.
//
// Not thread-safe: one gate per thread (the node's lock covers the controller's listener).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "deploy/drop_counters.hpp"
#include "runtime/discovery.hpp"
#include "runtime/loop_stats.hpp"

namespace tdswitch::deploy {

class SenderGate final {
 public:
  explicit SenderGate(runtime::DiscoveryBarrier& barrier) : barrier_(barrier) {}

  // Whether the sample that `reader` got from `publication` may be from `role`. False (and counted
  // in `drops.foreign_writer`, its claimed role named) otherwise.
  bool accept(dds_entity_t reader, dds_instance_handle_t publication, std::string_view role, DropCounters& drops);

 private:
  struct Seen {
    dds_instance_handle_t publication = 0;
    dds_instance_handle_t participant = 0;
    std::string role;  // the participant's role in this run ("" if it holds none)
  };
  struct Bound {
    std::string role;
    dds_instance_handle_t participant = 0;
  };
  const Seen* find(dds_entity_t reader, dds_instance_handle_t publication);

  runtime::DiscoveryBarrier& barrier_;
  std::vector<Seen> seen_;    // a handful of writers: a linear scan beats a map
  std::vector<Bound> bound_;  // role -> the first participant that wrote for it
  Seen stranger_;             // the last writer whose participant holds no role of this run
};

// A node's drops as its LoopStats carries them.
inline runtime::DropTally loop_stats_drops(const DropCounters& d) {
  return {d.invalid, d.wrong_run, d.stale, d.future, d.duplicate, d.unknown_agent, d.foreign_writer};
}

}  // namespace tdswitch::deploy

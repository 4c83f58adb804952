#pragma once
// When the main run saves a checkpoint and what goes in it (the stores and the cadence are in
// experiments/checkpoints): after the cadence's episodes, the last one, a stop and a failure.
#include <functional>
#include <string>

#include "experiments/checkpoints.hpp"
#include "facl/checkpoint.hpp"
#include "plant/episode_driver.hpp"

namespace tdswitch::experiments {

class Checkpointing final {
 public:
  // Makes the checkpoint of the state after `episode` from the driver's saved bytes and the run's
  // other components.
  using Build = std::function<facl::Checkpoint(int episode, const std::string& driver)>;
  // `snapshot`: keep the driver's bytes after every episode, so that a failure in the middle of
  // an episode (a deployed plant's ports throw) still saves the last complete one.
  Checkpointing(CheckpointStore& store, CheckpointCadence cadence, bool snapshot, Build build)
      : store_(store), clock_(cadence), snapshot_(snapshot), build_(std::move(build)) {}

  void after_episode(int e, const plant::EpisodeDriver& driver, bool last);
  void stopped(int e, const plant::EpisodeDriver& driver);
  void finish() { store_.wait(); }  // the last write must be on disk before the run says complete
  // A failure mid-episode: the snapshot of the last complete episode, if any (best effort).
  void failed();
  void save(int e, const std::string& driver);
  static std::string bytes_of(const plant::EpisodeDriver& driver);

 private:
  CheckpointStore& store_;
  CheckpointClock clock_;
  bool snapshot_;
  Build build_;
  std::string driver_bytes_;
  int at_ = -1;
};

}  // namespace tdswitch::experiments

#include "experiments/checkpointing.hpp"

#include <fmt/format.h>

namespace tdswitch::experiments {

void Checkpointing::after_episode(int e, const plant::EpisodeDriver& driver, bool last) {
  if (snapshot_) {
    driver_bytes_ = bytes_of(driver);
    at_ = e;
  }
  if (last || clock_.due(e)) save(e, snapshot_ ? driver_bytes_ : bytes_of(driver));
}

void Checkpointing::stopped(int e, const plant::EpisodeDriver& driver) {
  save(e, snapshot_ ? driver_bytes_ : bytes_of(driver));
  store_.wait();
}

void Checkpointing::failed() {
  if (!snapshot_ || at_ < 0) return;
  try {
    store_.wait();
    store_.save(at_, build_(at_, driver_bytes_), false);  // not fsync'ed: a stopped plant ends within 100 ms
    fmt::print(stderr, "saved the checkpoint of episode {} in {}\n", at_, store_.dir().string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "could not save the checkpoint of episode {}: {}\n", at_, e.what());
  }
}

void Checkpointing::save(int e, const std::string& driver) {
  store_.save_async(e, build_(e, driver));
  clock_.saved();
}

std::string Checkpointing::bytes_of(const plant::EpisodeDriver& driver) {
  facl::StateWriter w;
  driver.save_state(w);
  return w.bytes();
}

}  // namespace tdswitch::experiments

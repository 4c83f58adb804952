#include "experiments/episode_loop.hpp"

#include <chrono>
#include <string>

namespace tdswitch::experiments {

Played play(plant::EpisodeDriver& driver, const std::stop_token& stop, int episodes, EpisodeCsv* csv, History* history, Progress* progress,
            const std::function<void(int)>& after_episode,
            const std::function<void(std::span<const plant::EpisodeRecord>)>& on_records, Checkpointing* checkpoints) {
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t steps_before = driver.agent_steps();
  std::span<const plant::EpisodeRecord> last;
  for (int e = driver.episodes_played(); e < episodes; ++e) {  // a resumed driver has played some
    try {
      last = driver.play_episode();
    } catch (...) {
      if (checkpoints) checkpoints->failed();
      throw;
    }
    if (csv) csv->write(last);
    if (history) history->add(last);
    if (progress) progress->update(e + 1, last);
    if (after_episode) after_episode(e + 1);
    if (on_records) on_records(last);
    if (checkpoints) checkpoints->after_episode(e + 1, driver, e + 1 == episodes);
    if (stop.stop_requested() && e + 1 < episodes) {
      if (checkpoints) checkpoints->stopped(e + 1, driver);
      throw facl::Interrupted("stopped by a signal after episode " + std::to_string(e + 1));
    }
  }
  if (checkpoints) checkpoints->finish();
  if (progress) progress->finish(episodes, last);
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
          driver.agent_steps() - steps_before};
}

}  // namespace tdswitch::experiments

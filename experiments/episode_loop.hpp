#pragma once
// Plays a driver's episodes, handing each one's records to whoever keeps them: the CSV, the
// history, the progress line, the caller's hooks and the checkpoints; stops after an episode on a
// signal.
#include <cstdint>
#include <functional>
#include <span>
#include <stop_token>

#include "experiments/checkpointing.hpp"
#include "experiments/history.hpp"
#include "experiments/progress.hpp"
#include "experiments/run_output.hpp"
#include "facl/interrupted.hpp"
#include "plant/episode_driver.hpp"

namespace tdswitch::experiments {

struct Played {
  double wall_seconds = 0.0;
  std::int64_t agent_steps = 0;
};

// Plays up to episode `episodes` (a resumed driver has played some); any of the sinks may be null or
// empty. `after_episode(e)` is called with the 1-based episode just played. Throws facl::Interrupted
// when `stop` is requested before the last episode (after saving a checkpoint).
Played play(plant::EpisodeDriver& driver, const std::stop_token& stop, int episodes, EpisodeCsv* csv, History* history, Progress* progress,
            const std::function<void(int)>& after_episode = {},
            const std::function<void(std::span<const plant::EpisodeRecord>)>& on_records = {},
            Checkpointing* checkpoints = nullptr);

}  // namespace tdswitch::experiments

#pragma once
// A user's game (a Python object, docs/python.md "A user's own game") as a plant::Game, so that the
// C++ episode driver plays it with the FACL LLP and the switch. Each call acquires the GIL (the run
// releases it); a method that returns NaN, an infinite value or an observation of the wrong shape
// is a ValueError naming it (e.g. CartGame.step).
#include "binding.hpp"

namespace tdswitch::python {

// The game's description read once from the object (agent_names, observation_ranges, action_bound,
// max_steps, environment, optional changes and fuzzy_sets) and the game itself.
assembly::OwnGame own_game(const py::object& game);

}  // namespace tdswitch::python

#pragma once
// `tdswitch sweep run|submit|status|collect|task DIR`: the runners of a plan that
// `tdswitch evaluate --plan DIR` or `tdswitch reproduce --plan DIR` wrote (docs/cluster.md).
//   run DIR --jobs N        the local pool
//   submit DIR --slurm      one Slurm job array per stage (studies/sweep_slurm)
//   status DIR              done, running, failed and missing jobs; the Slurm states
//   collect DIR             the report, once every job is done
//   task DIR STAGE OFFSET I one job (what a Slurm array task runs)
#include <stop_token>
#include <CLI/CLI.hpp>

#include <string>

#include "studies/sweep_slurm.hpp"

namespace tdswitch::studies {

class SweepCommand final {
 public:
  explicit SweepCommand(CLI::App& cli);
  bool parsed() const { return command_->parsed(); }
  int execute(const std::stop_token& stop);

 private:
  int status() const;
  CLI::App *command_, *run_, *submit_, *status_, *collect_, *task_;
  std::string dir_;
  int jobs_ = 2;
  bool slurm_ = false, force_ = false, quiet_ = false;
  SlurmOptions slurm_options_;
  std::size_t stage_ = 0, offset_ = 0, index_ = 0;
};

}  // namespace tdswitch::studies

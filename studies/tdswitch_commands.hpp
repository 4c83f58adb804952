#pragma once
// The subcommands of `tdswitch` (bin/tdswitch_main.cpp): each adds its flags to the CLI11 app in
// its constructor and does its work in execute().
//   run NAME --out DIR    one in-process experiment (experiments/experiments)
//   evaluate --out DIR    hallway-deploy for several seeds and switch modes, or the cross-LLP protocol
//   reproduce --out DIR   every experiment of both games, one report
//   config                every configuration key with its default and what it allows
//   export --fll FILE     one actor or critic of a policy file in fuzzylite's FLL
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "assembly/cli.hpp"
#include "assembly/config.hpp"
#include "studies/cross_evaluation.hpp"
#include "studies/evaluation.hpp"
#include "studies/reproduce.hpp"
#include "studies/run_job.hpp"

namespace tdswitch::studies {

class RunCommand final {
 public:
  explicit RunCommand(CLI::App& cli);
  bool parsed() const { return command_->parsed(); }
  // Stops after the current episode when `stop` is requested: throws facl::Interrupted (exit 130).
  int execute(const std::stop_token& stop) const;

 private:
  CLI::App* command_;
  RunJobOptions options_;
};

class EvaluateCommand final {
 public:
  explicit EvaluateCommand(CLI::App& cli);
  bool parsed() const { return command_->parsed(); }
  int execute();

 private:
  int cross_llp();  // --pretrain-seeds
  int one_llp();
  CLI::App* command_;
  EvaluationRequest eval_;
  CrossEvaluationRequest cross_;
  std::string out_, plan_, llp_, config_file_;
  std::vector<std::string> sets_, hlps_, variants_;
  std::optional<std::int64_t> episodes_;
};

class ReproduceCommand final {
 public:
  explicit ReproduceCommand(CLI::App& cli);
  bool parsed() const { return command_->parsed(); }
  int execute();

 private:
  CLI::App* command_;
  ReproduceRequest request_;
  std::string out_, plan_;
};

class ConfigCommand final {
 public:
  explicit ConfigCommand(CLI::App& cli);
  bool parsed() const { return command_->parsed(); }
  int execute() const;

 private:
  CLI::App* command_;
  std::string game_ = "hallway";
};

class ExportCommand final {
 public:
  explicit ExportCommand(CLI::App& cli);
  bool parsed() const { return command_->parsed(); }
  int execute() const;

 private:
  CLI::App* command_;
  std::string file_, entry_;
};

}  // namespace tdswitch::studies

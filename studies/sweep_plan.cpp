#include "studies/sweep_plan.hpp"

#include <fmt/format.h>
#include <fstream>

#include "assembly/source_commit.hpp"
#include "experiments/run_output.hpp"
#include "studies/run_job.hpp"

namespace tdswitch::studies {

using assembly::Config;
using assembly::ConfigError;
using assembly::source_commit;
using experiments::RunError;
using experiments::RunRequest;
using experiments::config_hash;
using experiments::write_file_atomically;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kFormat = 1;

json read_plan_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(fmt::format("sweep plan: '{}' is missing", file.string()));
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw ConfigError(fmt::format("sweep plan: '{}' does not parse: {}", file.string(), e.what()));
  }
}

json job_json(const SweepJob& j) {
  json needs = json::array();
  for (const auto& n : j.needs) needs.push_back(n.string());
  return {{"argv", j.argv}, {"out", j.out.string()}, {"needs", needs}, {"weight", j.weight}};
}

// Inside `dir` by path (both absolute and normal).
bool lies_inside(const fs::path& p, const fs::path& dir) {
  const auto rel = p.lexically_normal().lexically_relative(dir.lexically_normal());
  return !rel.empty() && *rel.begin() != "..";
}

SweepJob read_job(const json& j, const SweepPlan& plan, const std::string& where) {
  SweepJob job;
  try {
    job.argv = j.at("argv").get<std::vector<std::string>>();
    job.out = j.at("out").get<std::string>();
    for (const auto& n : j.at("needs")) job.needs.emplace_back(n.get<std::string>());
    job.weight = j.at("weight").get<double>();
  } catch (const json::exception& e) {
    throw ConfigError(fmt::format("{}: {}", where, e.what()));
  }
  if (job.argv.size() < 2 || job.argv[0] != plan.executable || job.argv[1] != "run")
    throw ConfigError(fmt::format("{}: field argv: not a `tdswitch run` of the plan's executable '{}'", where,
                                  plan.executable));
  if (!lies_inside(job.out, plan.dir))
    throw ConfigError(fmt::format("{}: field out: '{}' is not inside the plan folder {}", where, job.out.string(),
                                  plan.dir.string()));
  const auto options = parse_run_job(job.argv, where);  // refuses what does not parse
  if (fs::path(options.out) != job.out)
    throw ConfigError(fmt::format("{}: field out: '{}' is not the command line's --out '{}'", where, job.out.string(),
                                  options.out));
  return job;
}

void check_build(const SweepPlan& plan, const fs::path& file, bool force) {
  if (force) return;
  if (plan.commit != source_commit())
    throw ConfigError(fmt::format("sweep plan: '{}' field commit: made by build {}, this is {}; make the plan again "
                                  "or give --force", file.string(), plan.commit, source_commit()));
  if (plan.schema_hash != config_schema_hash())
    throw ConfigError(fmt::format("sweep plan: '{}' field schema_hash: another configuration schema ({}, this build's "
                                  "is {}); give --force to use it anyway", file.string(), plan.schema_hash,
                                  config_schema_hash()));
}

}  // namespace

std::string this_executable() { return fs::read_symlink("/proc/self/exe").string(); }

std::string config_schema_hash() {
  return config_hash(Config("hallway").to_yaml(true) + Config("territory").to_yaml(true));
}

std::string job_name(const SweepStage& stage, std::size_t index) { return fmt::format("{}/{}", stage.name, index); }

SweepJob sweep_job(const std::string& executable, const RunRequest& r, double weight,
                   const std::vector<std::string>& extra, std::vector<fs::path> needs) {
  SweepJob j{run_job_argv(executable, r, extra), r.out, std::move(needs), weight};
  if (j.needs.empty()) {
    if (r.llp) j.needs.push_back(*r.llp);
    for (const auto& p : r.more_llps) j.needs.push_back(p);
    if (r.hlp) j.needs.push_back(*r.hlp);
  }
  // The command line must make the same run (what the completion marker records).
  if (extra.empty()) {
    const RunRequest back = parse_run_job(j.argv, r.out.string()).request();
    if (back.config.to_yaml() != r.config.to_yaml() || back.llp != r.llp || back.hlp != r.hlp ||
        back.more_llps != r.more_llps)
      throw RunError(fmt::format("sweep plan: the command line of {} does not make its run", r.out.string()));
  }
  return j;
}

void write_sweep_plan(const SweepPlan& plan) {
  const fs::path dir = plan.dir / "plan";
  experiments::prepare_output_folder(dir);
  json stages = json::array();
  for (const auto& s : plan.stages) {
    json jobs = json::array();
    for (const auto& j : s.jobs) jobs.push_back(job_json(j));
    const std::string file = s.name + ".jobs.json";
    write_file_atomically(dir / file, jobs.dump(1) + "\n");
    stages.push_back({{"name", s.name}, {"jobs_file", file}, {"jobs", s.jobs.size()},
                      {"resources", {{"cpus_per_task", s.cpus_per_task}, {"memory_mb", s.memory_mb},
                                     {"time_limit_minutes", s.time_limit_minutes}}}});
  }
  const json top{{"format", kFormat},          {"kind", plan.kind},       {"dir", plan.dir.string()},
                 {"executable", plan.executable}, {"commit", plan.commit}, {"schema_hash", plan.schema_hash},
                 {"request", plan.request},     {"stages", stages},
                 {"report", {{"kind", plan.kind},
                             {"built_from", "the request above and the output folders of every job, read when "
                                            "`tdswitch sweep collect` runs"}}}};
  write_file_atomically(dir / "plan.json", top.dump(2) + "\n");
}

SweepPlan read_sweep_plan(const fs::path& dir_in, bool force) {
  if (dir_in.is_relative()) throw ConfigError(fmt::format("sweep: '{}' is a relative path; give the plan folder's "
                                                          "absolute path", dir_in.string()));
  const fs::path dir = dir_in.lexically_normal();
  const fs::path file = dir / "plan" / "plan.json";
  const json top = read_plan_file(file);
  SweepPlan plan;
  try {
    if (top.at("format").get<int>() != kFormat) throw ConfigError("format: not " + std::to_string(kFormat));
    plan.dir = top.at("dir").get<std::string>();
    plan.kind = top.at("kind").get<std::string>();
    plan.request = top.at("request");
    plan.executable = top.at("executable").get<std::string>();
    plan.commit = top.at("commit").get<std::string>();
    plan.schema_hash = top.at("schema_hash").get<std::string>();
  } catch (const std::exception& e) {
    throw ConfigError(fmt::format("sweep plan: '{}': {}", file.string(), e.what()));
  }
  if (plan.dir.lexically_normal() != dir)
    throw ConfigError(fmt::format("sweep plan: '{}' field dir: made for {}, found in {}", file.string(),
                                  plan.dir.string(), dir.string()));
  plan.dir = dir;
  check_build(plan, file, force);
  for (const auto& s : top.at("stages")) {
    SweepStage stage;
    try {
      stage.name = s.at("name").get<std::string>();
      stage.cpus_per_task = s.at("resources").at("cpus_per_task").get<int>();
      stage.memory_mb = s.at("resources").at("memory_mb").get<int>();
      stage.time_limit_minutes = s.at("resources").at("time_limit_minutes").get<int>();
    } catch (const json::exception& e) {
      throw ConfigError(fmt::format("sweep plan: '{}' field stages: {}", file.string(), e.what()));
    }
    const fs::path jobs_file = dir / "plan" / s.at("jobs_file").get<std::string>();
    const json jobs = read_plan_file(jobs_file);
    if (!jobs.is_array()) throw ConfigError(fmt::format("sweep plan: '{}' is not a list of jobs", jobs_file.string()));
    for (std::size_t i = 0; i < jobs.size(); ++i)
      stage.jobs.push_back(read_job(jobs[i], plan, fmt::format("sweep plan: '{}' job {}", jobs_file.string(), i)));
    plan.stages.push_back(std::move(stage));
  }
  return plan;
}

}  // namespace tdswitch::studies

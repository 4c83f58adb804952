# Many runs and their verdicts: evaluate (one LLP), cross-evaluation (many), reproduce, parallel runs.
add_library(tdswitch_studies evaluation.cpp cross_evaluation.cpp parallel_runs.cpp reproduce.cpp reproduce_plan.cpp
            reproduce_metrics.cpp reproduce_report.cpp reproduce_report_hallway.cpp run_job.cpp
            sweep_plan.cpp sweep_runs.cpp sweep_studies.cpp sweep_slurm.cpp)
tdswitch_folder_includes(tdswitch_studies studies PUBLIC)
target_link_libraries(tdswitch_studies PUBLIC tdswitch_experiments tdswitch_cli PRIVATE fmt::fmt)
# The subcommands of `tdswitch` (bin/tdswitch_main.cpp).
add_library(tdswitch_commands tdswitch_commands.cpp sweep_command.cpp)
target_link_libraries(tdswitch_commands PUBLIC tdswitch_studies tdswitch_cli PRIVATE tdswitch_fll_export)

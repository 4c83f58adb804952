# The three protocols in one process (pretrain, switch-train, deploy), with their in-process ports,
# calibration, checkpoints, run outputs and the segment judgement of a deployment.
add_library(tdswitch_experiments experiments.cpp experiment_context.cpp main_run.cpp episode_loop.cpp history.cpp
  checkpointing.cpp pretraining.cpp switch_training.cpp switch_validation.cpp deployment.cpp experiment_switches.cpp
  prerequisites.cpp plotting.cpp run_output.cpp run_summary.cpp progress.cpp calibration.cpp checkpoints.cpp
  segment_judgement.cpp)
tdswitch_folder_includes(tdswitch_experiments experiments PUBLIC)
target_link_libraries(tdswitch_experiments PUBLIC tdswitch_assembly PRIVATE fmt::fmt)

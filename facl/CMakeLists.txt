# Fuzzy partition, sparse Takagi-Sugeno inference, actor-critic, policy files. No DDS.
add_library(tdswitch_facl fuzzy_partition.cpp normal.cpp rule_base.cpp actor_critic.cpp policy_file.cpp checkpoint.cpp)
tdswitch_folder_includes(tdswitch_facl facl PUBLIC)
target_link_libraries(tdswitch_facl PUBLIC Eigen3::Eigen)

# The FLL (fuzzylite) writer of a policy: text only, no fuzzylite dependency.
add_library(tdswitch_fll_export fll_export.cpp)
target_link_libraries(tdswitch_fll_export PUBLIC tdswitch_facl)

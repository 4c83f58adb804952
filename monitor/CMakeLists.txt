# The tdswitch-monitor library: watch a running deployment from the console (list, echo, hz, dash,
# record). Reads only: the built-in discovery topics and the run's topics, as a late joiner.
add_library(tdswitch_monitor run_graph.cpp topic_tap.cpp dash.cpp commands.cpp monitor_cli.cpp)
tdswitch_folder_includes(tdswitch_monitor monitor PUBLIC)
target_link_libraries(tdswitch_monitor PUBLIC tdswitch_monitor_rate tdswitch_runtime nlohmann_json::nlohmann_json fmt::fmt CLI11::CLI11)

# hz's rate window: plain arithmetic on timestamps, no DDS (unit-tested alone).
add_library(tdswitch_monitor_rate rate.cpp)
tdswitch_folder_includes(tdswitch_monitor_rate monitor PUBLIC)

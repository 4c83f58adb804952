# tdswitch-monitor: watch a running deployment from the console (list, echo, hz, dash, record).
# Reads only: the built-in discovery topics and the run's topics, as a late joiner.
add_library(tdswitch_monitor run_graph.cpp topic_tap.cpp rate.cpp dash.cpp commands.cpp)
target_link_libraries(tdswitch_monitor PUBLIC tdswitch_runtime nlohmann_json::nlohmann_json fmt::fmt)

add_executable(tdswitch-monitor monitor_main.cpp)
target_link_libraries(tdswitch-monitor PRIVATE tdswitch_monitor CLI11::CLI11)

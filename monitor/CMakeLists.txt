# The tdswitch-monitor library: watch a running deployment from the console (list, echo, hz, dash,
# record) or the browser (serve). Reads only: the built-in discovery topics and the run's topics, as
# a late joiner.
find_path(HTTPLIB_INCLUDE_DIR httplib.h REQUIRED)  # Debian's libcpp-httplib-dev (its header and a compiled part)
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)

# The page and its script, built into the binary (monitor/web_assets.hpp).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html TDSWITCH_INDEX_HTML)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/app.js TDSWITCH_APP_JS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS web/index.html web/app.js)
configure_file(web_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp @ONLY)

add_library(tdswitch_monitor run_graph.cpp topic_tap.cpp dash.cpp commands.cpp monitor_cli.cpp live_feed.cpp
            recorded_runs.cpp web_server.cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
tdswitch_folder_includes(tdswitch_monitor monitor PUBLIC)
target_include_directories(tdswitch_monitor SYSTEM PRIVATE ${HTTPLIB_INCLUDE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(tdswitch_monitor PUBLIC tdswitch_monitor_rate tdswitch_runtime nlohmann_json::nlohmann_json fmt::fmt CLI11::CLI11
                      PRIVATE ${HTTPLIB_LIBRARY} Threads::Threads)

# hz's rate window: plain arithmetic on timestamps, no DDS (unit-tested alone).
add_library(tdswitch_monitor_rate rate.cpp)
tdswitch_folder_includes(tdswitch_monitor_rate monitor PUBLIC)

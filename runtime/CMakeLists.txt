# DDS runtime: RAII over the Cyclone C API, QoS profiles, the loopback config, the discovery barrier
# and the fixed-rate loop. The only library that compiles the generated topic code (tdswitch_idl).
find_package(Threads REQUIRED)

add_library(tdswitch_runtime dds.cpp qos.cpp config.cpp discovery.cpp fixed_rate_loop.cpp timing_series.cpp cpu_affinity.cpp)
target_include_directories(tdswitch_runtime PUBLIC ${PROJECT_SOURCE_DIR}
  # The generated tdswitch.h, without linking tdswitch_idl (which would compile tdswitch.c again).
  $<TARGET_PROPERTY:tdswitch_idl,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(tdswitch_runtime PRIVATE tdswitch_idl PUBLIC CycloneDDS::ddsc Threads::Threads)

# The episode driver's ports over DDS (the plant side of a deployed run).
add_library(tdswitch_dds_ports dds_ports.cpp)
target_link_libraries(tdswitch_dds_ports PUBLIC tdswitch_runtime tdswitch_plant)

# tdswitch-launch: starts a deployed run's nodes as child processes (also trains the prerequisites
# in-process, hence tdswitch_app).
add_executable(tdswitch-launch launch_main.cpp)
target_link_libraries(tdswitch-launch PRIVATE tdswitch_runtime tdswitch_app CLI11::CLI11)
add_dependencies(tdswitch-launch tdswitch-plant tdswitch-controller tdswitch-switch)

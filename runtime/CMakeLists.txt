# DDS runtime, middleware only: RAII over the Cyclone C API, QoS profiles, the loopback config, the
# discovery barrier, the fixed-rate loop, timing, CPU affinity, LoopStats. It knows nothing of games
# or experiments. The only library that compiles the generated topic code (tdswitch_idl).
find_package(Threads REQUIRED)

# CPU pinning and scheduling alone, without DDS: also for the Fast DDS controller (deploy/fastdds).
add_library(tdswitch_cpu cpu_affinity.cpp)
tdswitch_folder_includes(tdswitch_cpu runtime PUBLIC)
# The process's one stop request (SIGINT/SIGTERM) without DDS: also for `tdswitch` and Fast DDS.
add_library(tdswitch_stop_signal stop_signal.cpp)
tdswitch_folder_includes(tdswitch_stop_signal runtime PUBLIC)
target_link_libraries(tdswitch_stop_signal PUBLIC Threads::Threads)
# The topics' names, QoS policy values and partitions as data (topic_table.hpp): no vendor header,
# so that runtime/qos (Cyclone) and the Fast DDS controller build their QoS from the same table.
add_library(tdswitch_topic_table INTERFACE)
tdswitch_folder_includes(tdswitch_topic_table runtime INTERFACE)

if(NOT TDSWITCH_WITH_DDS)
  return()
endif()
# libcrypto: the sealed discovery identity under --secure (AES-256-GCM, HMAC-SHA256, the subject hash).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

add_library(tdswitch_runtime dds.cpp qos.cpp config.cpp discovery.cpp fixed_rate_loop.cpp timing_series.cpp security.cpp
  sealed_identity.cpp)
tdswitch_folder_includes(tdswitch_runtime runtime PUBLIC)
target_include_directories(tdswitch_runtime PUBLIC
  # The generated tdswitch.h, without linking tdswitch_idl (which would compile tdswitch.c again).
  $<TARGET_PROPERTY:tdswitch_idl,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(tdswitch_runtime PRIVATE tdswitch_idl OpenSSL::Crypto PUBLIC tdswitch_cpu tdswitch_stop_signal tdswitch_topic_table CycloneDDS::ddsc Threads::Threads)

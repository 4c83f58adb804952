# Unit tests: one executable per unit, named after it (tests/<folder>/<unit>_test.cpp). Every test
# is labelled "unit" and must finish well within its 60 s timeout (the whole suite takes seconds).
# A test links only the library of its folder (tests/plant/x_test.cpp: tdswitch_plant).
include(GoogleTest)

# The floors as include edges between folders (docs/architecture.md, The floors): fails on a forbidden include.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layout.include_edges
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/include_edges.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layout.include_edges PROPERTIES LABELS unit TIMEOUT 60)
# The repository stands on its own: no citation of files outside it, a README under 200 lines,
# no broken relative link in the README or docs/, and every cited section of docs/design.md exists.
add_test(NAME layout.self_contained
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout/self_contained.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layout.self_contained PROPERTIES LABELS unit TIMEOUT 60)
# No production function over 80 lines, lambdas counted in their enclosing function (universal-ctags).
add_test(NAME layout.function_lengths
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout/function_lengths.sh ${PROJECT_SOURCE_DIR} 80)
set_tests_properties(layout.function_lengths PROPERTIES LABELS unit TIMEOUT 60)
# No floor holds more than 25 % of the production lines.
add_test(NAME layout.floor_sizes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout/floor_sizes.sh ${PROJECT_SOURCE_DIR} 25)
set_tests_properties(layout.floor_sizes PROPERTIES LABELS unit TIMEOUT 60)
# Switch modes are chosen through the mode table (switch/switch_modes): their names appear nowhere
# else in production C++, and no mode is compared as a string.
add_test(NAME layout.mode_table
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/mode_table.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layout.mode_table PROPERTIES LABELS unit TIMEOUT 60)
# docs/architecture.md's targets table names every library and executable outside tests/, in its
# folder, and no target that does not exist (read from the CMakeLists.txt files).
add_test(NAME layout.architecture_targets
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/architecture_targets.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layout.architecture_targets PROPERTIES LABELS unit TIMEOUT 60)
# One namespace per folder (tests/<folder> counts as <folder>), none declared in two folders; the
# folder -> namespace mapping is in the script.
add_test(NAME layout.namespaces
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/namespaces.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layout.namespaces PROPERTIES LABELS unit TIMEOUT 60)

# LINKS names the libraries when the folder's default (tdswitch_<folder>) is more than the unit needs.
function(tdswitch_unit_test source)
  cmake_parse_arguments(ARG "" "" "LINKS" ${ARGN})
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(folder ${source} DIRECTORY)
  if(NOT ARG_LINKS)
    set(ARG_LINKS tdswitch_${folder})
  endif()
  add_executable(${name} ${source})
  # Test binaries stay out of build/bin, which holds what users run.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock ${ARG_LINKS})
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 30
    PROPERTIES LABELS unit TIMEOUT 60)
endfunction()

tdswitch_unit_test(facl/fuzzy_partition_test.cpp)
tdswitch_unit_test(facl/rule_base_test.cpp)
tdswitch_unit_test(facl/actor_critic_test.cpp)
tdswitch_unit_test(facl/td_stats_test.cpp)
tdswitch_unit_test(facl/policy_file_test.cpp)
tdswitch_unit_test(facl/checkpoint_test.cpp)
tdswitch_unit_test(facl/random_test.cpp)
tdswitch_unit_test(facl/normal_test.cpp)
tdswitch_unit_test(plant/hallway_test.cpp)
tdswitch_unit_test(plant/environment_test.cpp)
tdswitch_unit_test(plant/episode_driver_test.cpp)
tdswitch_unit_test(controllers/llp_agent_test.cpp)
tdswitch_unit_test(controllers/span_review_test.cpp)
tdswitch_unit_test(switch/learning_switch_test.cpp)
tdswitch_unit_test(switch/baseline_switches_test.cpp)
tdswitch_unit_test(switch/team_test.cpp)
tdswitch_unit_test(switch/change_detectors_test.cpp)
tdswitch_unit_test(runtime/stop_signal_test.cpp LINKS tdswitch_stop_signal)
tdswitch_unit_test(messages/role_test.cpp)
# The role applications of tdswitch-controller, -switch and -plant against fake nodes and peers.
if(TARGET tdswitch_node_apps)
  tdswitch_unit_test(launch/controller_app_test.cpp LINKS tdswitch_node_apps)
  tdswitch_unit_test(launch/switch_app_test.cpp LINKS tdswitch_node_apps)
endif()
if(TARGET tdswitch_plant_app)
  tdswitch_unit_test(launch/plant_app_test.cpp LINKS tdswitch_plant_app)
endif()

# CLI tests: whole runs of the tdswitch command (bash scripts, each with its own temporary folder and
# a timeout on every command).
function(tdswitch_cli_test name timeout)
  add_test(NAME cli.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${name}_test.sh)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT ${timeout}
                       ENVIRONMENT "TDSWITCH=$<TARGET_FILE:tdswitch>")
endfunction()

tdswitch_cli_test(bad_input 120)
tdswitch_cli_test(output_rules 120)
tdswitch_cli_test(resume 120)
tdswitch_cli_test(determinism 300)
# Three small runs' episodes.csv against pinned sha256 (docs/testing.md, Golden values).
tdswitch_cli_test(golden 120)
tdswitch_cli_test(learning 300)
tdswitch_cli_test(switch_modes 300)
tdswitch_cli_test(switch_reaction 300)
tdswitch_cli_test(switch_collapse 300)
tdswitch_cli_test(cross_llp 600)
tdswitch_cli_test(reproduce 600)
# `cmake --install` into a temporary prefix: --version of every installed executable, an installed run.
tdswitch_cli_test(install 300)
set_property(TEST cli.install APPEND PROPERTY ENVIRONMENT "BUILD_DIR=${CMAKE_BINARY_DIR}" "CMAKE=${CMAKE_COMMAND}"
             "SOURCE_DIR=${PROJECT_SOURCE_DIR}" "VERSION=${PROJECT_VERSION}")
tdswitch_cli_test(sweep_plan 300)
tdswitch_cli_test(slurm_sweep 900)
set_tests_properties(cli.slurm_sweep PROPERTIES RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
tdswitch_unit_test(plant/territory_test.cpp)
tdswitch_unit_test(assembly/config_test.cpp)
tdswitch_unit_test(assembly/parameters_test.cpp)
tdswitch_unit_test(assembly/hlp_file_test.cpp)
tdswitch_unit_test(experiments/calibration_test.cpp)
tdswitch_unit_test(experiments/experiments_test.cpp)
tdswitch_unit_test(experiments/checkpoints_test.cpp)
tdswitch_unit_test(experiments/run_summary_test.cpp)
tdswitch_unit_test(assembly/cli_test.cpp LINKS tdswitch_cli)
tdswitch_unit_test(studies/cross_evaluation_test.cpp)
target_compile_definitions(cross_evaluation_test PRIVATE TDSWITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tdswitch_unit_test(studies/reproduce_test.cpp)
tdswitch_unit_test(studies/completion_test.cpp)
tdswitch_unit_test(plant/scripted_opponents_test.cpp)
# The deployed nodes' protocols, without DDS (deploy/ is built only with TDSWITCH_WITH_DDS).
if(TARGET tdswitch_deploy_protocol)
  tdswitch_unit_test(deploy/controller_protocol_test.cpp LINKS tdswitch_deploy_protocol)
  tdswitch_unit_test(deploy/report_aggregator_test.cpp LINKS tdswitch_deploy_protocol)
  tdswitch_unit_test(deploy/plant_checks_test.cpp LINKS tdswitch_deploy_protocol)
  tdswitch_unit_test(deploy/plant_summary_test.cpp)
endif()
if(TARGET tdswitch_monitor_rate)
  tdswitch_unit_test(monitor/rate_test.cpp LINKS tdswitch_monitor_rate)
endif()
# The Fast DDS controller's QoS against the table runtime/qos builds Cyclone's from (no DDS traffic).
if(TARGET tdswitch_deploy_fastdds)
  tdswitch_unit_test(deploy/fastdds_qos_test.cpp LINKS tdswitch_deploy_fastdds)
endif()
# serve's recorded runs (files only; the library links DDS, so only where the monitor is built).
if(TARGET tdswitch_monitor)
  tdswitch_unit_test(monitor/recorded_runs_test.cpp LINKS tdswitch_monitor)
endif()
# tdswitch-launch's supervision, with `sh -c` commands as children, and the nodes' status files;
# the plan of a launch's nodes (their argv) needs the launcher's library, hence DDS to build.
tdswitch_unit_test(launch/launcher_supervisor_test.cpp LINKS tdswitch_launch_supervisor)
tdswitch_unit_test(launch/launcher_status_test.cpp LINKS tdswitch_launch_supervisor tdswitch_experiments)
if(TARGET tdswitch_launch)
  tdswitch_unit_test(launch/launcher_plan_test.cpp LINKS tdswitch_launch)
endif()

# DDS runtime tests (runtime/): labelled "dds", the loop-timing ones also "timing" (run serially, so
# that no other test competes for the 2 cores). Each test uses its own run id, hence partition, and
# every wait has a timeout. runtime_peer is a helper process some of them start, not a test.
if(TARGET tdswitch_runtime)
  add_executable(runtime_peer runtime/runtime_peer.cpp)
  set_target_properties(runtime_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(runtime_peer PRIVATE tdswitch_runtime)

  function(tdswitch_runtime_test source)
    cmake_parse_arguments(ARG "TIMING" "" "" ${ARGN})
    get_filename_component(unit ${source} NAME_WE)
    set(name runtime_${unit})  # e.g. runtime_config_test: assembly/ has a config_test of its own
    add_executable(${name} ${source})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/runtime)
    target_link_libraries(${name} PRIVATE GTest::gtest_main tdswitch_runtime)
    target_compile_definitions(${name} PRIVATE TDSWITCH_RUNTIME_PEER="$<TARGET_FILE:runtime_peer>")
    add_dependencies(${name} runtime_peer)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS dds TIMEOUT 60)
    if(ARG_TIMING)
      # A list does not survive gtest_discover_tests' PROPERTIES: label the discovered tests (listed
      # in ${name}_TESTS) from a script ctest runs after the discovery's own.
      set(script ${CMAKE_CURRENT_BINARY_DIR}/${name}_timing.cmake)
      file(WRITE ${script} "if(DEFINED ${name}_TESTS)\n"
                           "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"dds;timing\" RUN_SERIAL TRUE)\n"
                           "endif()\n")
      set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
    endif()
  endfunction()

  tdswitch_runtime_test(runtime/dds_test.cpp)
  tdswitch_runtime_test(runtime/qos_test.cpp)
  # docs/protocol.md's QoS tables against runtime/qos.
  tdswitch_runtime_test(runtime/protocol_doc_test.cpp)
  target_compile_definitions(runtime_protocol_doc_test PRIVATE TDSWITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tdswitch_runtime_test(runtime/config_test.cpp)
  tdswitch_runtime_test(runtime/security_test.cpp)
  tdswitch_runtime_test(runtime/sealed_identity_test.cpp)
  tdswitch_runtime_test(runtime/discovery_test.cpp)
  tdswitch_runtime_test(runtime/cpu_affinity_test.cpp)
  tdswitch_runtime_test(runtime/timing_series_test.cpp)
  tdswitch_runtime_test(runtime/fixed_rate_loop_test.cpp TIMING)
  target_link_libraries(runtime_fixed_rate_loop_test PRIVATE nlohmann_json::nlohmann_json)  # cyclictest's JSON

  # The driver's DDS ports against a fake peer in the same process (label dds).
  add_executable(dds_ports_test deploy/dds_ports_test.cpp)
  set_target_properties(dds_ports_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_include_directories(dds_ports_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dds_ports_test PRIVATE GTest::gtest_main tdswitch_deploy)
  gtest_discover_tests(dds_ports_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS dds TIMEOUT 60)
  # What does not match, named: the plant's endpoint audit against Cyclone peers in this process.
  add_executable(run_membership_test deploy/run_membership_test.cpp)
  set_target_properties(run_membership_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_include_directories(run_membership_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(run_membership_test PRIVATE GTest::gtest_main tdswitch_deploy)
  gtest_discover_tests(run_membership_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS dds TIMEOUT 60)

  add_executable(endpoint_audit_test deploy/endpoint_audit_test.cpp)
  set_target_properties(endpoint_audit_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_include_directories(endpoint_audit_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(endpoint_audit_test PRIVATE GTest::gtest_main tdswitch_deploy)
  gtest_discover_tests(endpoint_audit_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS dds TIMEOUT 60)
  # The monitor's run graph from the built-in topics, against participants of the same process.
  add_executable(run_graph_test monitor/run_graph_test.cpp)
  set_target_properties(run_graph_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_include_directories(run_graph_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(run_graph_test PRIVATE GTest::gtest_main tdswitch_monitor)
  gtest_discover_tests(run_graph_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS dds TIMEOUT 60)

  # The node classes, the sender gate and the monitor's commands against fake peers in this process,
  # each test on a run (partition) of its own (label dds, as dds_ports_test).
  function(tdswitch_dds_unit_test source library)
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE GTest::gtest_main ${library})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS dds TIMEOUT 60)
  endfunction()
  tdswitch_dds_unit_test(deploy/sender_gate_test.cpp tdswitch_deploy)
  tdswitch_dds_unit_test(deploy/controller_node_test.cpp tdswitch_deploy)
  tdswitch_dds_unit_test(deploy/switch_node_test.cpp tdswitch_deploy)
  tdswitch_dds_unit_test(deploy/plant_node_test.cpp tdswitch_deploy)
  tdswitch_dds_unit_test(monitor/commands_test.cpp tdswitch_monitor)
  # The plant's driver fiber: no DDS, a unit test of the deploy library.
  tdswitch_unit_test(deploy/driver_fiber_test.cpp LINKS tdswitch_deploy)

  # Deployed runs (tdswitch-launch, the nodes, a rogue publisher): bash scripts, label "dds", each
  # with its own run ids and temporary folder, killing what it started by pid.
  add_executable(rogue_publisher deploy/rogue_publisher.cpp)
  set_target_properties(rogue_publisher PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(rogue_publisher PRIVATE tdswitch_runtime)
  add_executable(loop_observer deploy/loop_observer.cpp)
  set_target_properties(loop_observer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(loop_observer PRIVATE tdswitch_runtime nlohmann_json::nlohmann_json)
  # A test-only LD_PRELOAD shim: one process's sends delayed (loop_timing_test.sh's slower stack).
  add_library(slow_send_shim SHARED deploy/slow_send_shim.c)
  set_target_properties(slow_send_shim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(slow_send_shim PRIVATE ${CMAKE_DL_LIBS})
  target_compile_options(slow_send_shim PRIVATE -Wno-pedantic)  # dlsym returns functions as void *
  add_executable(secure_probe deploy/secure_probe.cpp)
  set_target_properties(secure_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(secure_probe PRIVATE tdswitch_runtime)
  function(tdswitch_deploy_test name script timeout)
    add_test(NAME deploy.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/${script}_test.sh ${ARGN})
    set_tests_properties(deploy.${name} PROPERTIES LABELS dds TIMEOUT ${timeout}
      ENVIRONMENT "TDSWITCH_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};ROGUE=$<TARGET_FILE:rogue_publisher>;OBSERVER=$<TARGET_FILE:loop_observer>;PROBE=$<TARGET_FILE:secure_probe>")
  endfunction()
  tdswitch_deploy_test(equivalence_hallway equivalence 90 hallway 30)
  tdswitch_deploy_test(equivalence_territory equivalence 90 territory 10)
  tdswitch_deploy_test(equivalence_agent_switches equivalence 90 hallway 10 switch.scope=agent switch.mode=threshold)
  # The plant's steps on its own thread (waitset) rather than on the receive thread (the default).
  tdswitch_deploy_test(equivalence_waitset equivalence 90 hallway 10 deploy.plant_delivery=waitset)
  # The deployed controllers learn with llp.deploy_sigma, as the in-process deploy run does.
  tdswitch_deploy_test(equivalence_deploy_sigma equivalence 90 hallway 10 switch.mode=on llp.deploy_sigma=0.6)
  # Every switch mode deployed (issue 37): the lockstep run of each mode is byte-identical to its
  # in-process twin (episodes.csv, policies), so a switch node that decided otherwise fails it. The
  # learned mode is equivalence_hallway and equivalence_territory; a random schedule with changes
  # every 4 episodes gives the calibrated modes something to react to.
  foreach(game hallway territory)
    foreach(mode off on threshold scaled-threshold cusum page-hinkley adwin success-threshold oracle)
      tdswitch_deploy_test(equivalence_${game}_${mode} equivalence 120 ${game} 12 switch.mode=${mode}
                           env.schedule=random env.change_every=4 switch.detector_span=3 switch.min_on=2 switch.oracle_span=2
                           switch.calibration_episodes=20)
    endforeach()
  endforeach()
  # The calibrated baselines deciding in real time (issue 37): no learning before the schedule's one
  # change, learning after it, each decision the switch node's. A drastic change each mode can see:
  # a heavy plant (every episode fails) for success-threshold, a light one (TD std ~15x) for a detector.
  tdswitch_deploy_test(realtime_switch_success_threshold realtime_switch 150 success-threshold heavy)
  tdswitch_deploy_test(realtime_switch_page_hinkley realtime_switch 150 page-hinkley light)
  # The launcher refuses a bad --hlp or --llp before it trains or starts anything.
  tdswitch_deploy_test(launcher_refusals launcher_refusals 120)
  tdswitch_deploy_test(isolation isolation 90)
  # Mixed vendors (issue 25): tdswitch-controller-fastdds for the second agent, by the launcher and
  # by hand (with tdswitch-monitor list); the five wrong settings named by the plant; the flags.
  # Skipped (77) where Fast DDS is not installed.
  tdswitch_deploy_test(mixed_vendor_hallway mixed_vendor 150 launch hallway 30)
  tdswitch_deploy_test(mixed_vendor_territory mixed_vendor 150 launch territory 10)
  tdswitch_deploy_test(mixed_vendor_by_hand mixed_vendor 150 by-hand hallway 10)
  tdswitch_deploy_test(mixed_vendor_by_hand_territory mixed_vendor 150 by-hand territory 5)
  tdswitch_deploy_test(fastdds_flags fastdds_flags 60)
  set_tests_properties(deploy.mixed_vendor_hallway deploy.mixed_vendor_territory deploy.mixed_vendor_by_hand
                       deploy.mixed_vendor_by_hand_territory deploy.fastdds_flags PROPERTIES SKIP_RETURN_CODE 77)
  # (data representation: Fast DDS 2.9 announces none; endpoint_audit_test shows it with a Cyclone peer)
  foreach(policy reliability durability partition type)
    tdswitch_deploy_test(mismatch_${policy} mismatch 90 ${policy})
    set_tests_properties(deploy.mismatch_${policy} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
  tdswitch_deploy_test(auto_prerequisites auto_prerequisites 90)
  tdswitch_deploy_test(controller_killed controller_killed 90)
  tdswitch_deploy_test(missing_participant missing_participant 60)
  tdswitch_deploy_test(rogue rogue 90)
  tdswitch_deploy_test(rogue_realtime rogue_realtime 90)
  tdswitch_deploy_test(duplicate_role duplicate_role 90)
  # tdswitch-launch's progress under a pseudo-terminal and without one (issue 23).
  tdswitch_deploy_test(launch_progress launch_progress 200)
  # DDS Security (--secure; tdswitch-certs): equivalence, an unauthenticated probe, wrong permissions.
  tdswitch_deploy_test(secure secure 120)
  # What crosses the wire: tshark on lo during a plain and a --secure launch (skipped, 77, only
  # when tshark is missing or cannot capture; scripts/quickstart.sh test installs it).
  tdswitch_deploy_test(wire wire 300)
  set_tests_properties(deploy.wire PROPERTIES SKIP_RETURN_CODE 77)
  # Two network namespaces joined by a veth pair (root and `ip netns`; skipped otherwise), plain and
  # --secure: equivalence, loss, a cut link. They change the host's namespaces: one at a time.
  tdswitch_deploy_test(two_hosts two_hosts 240 plain)
  tdswitch_deploy_test(two_hosts_secure two_hosts 240 secure)
  set_tests_properties(deploy.two_hosts deploy.two_hosts_secure PROPERTIES RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
  # Failures in real time and at the launcher; their time limits need the machine to themselves.
  foreach(kind controller switch plant sigterm-plant sigterm-controller sigterm-switch stall launcher)
    tdswitch_deploy_test(failure_${kind} failures 90 ${kind})
    set_tests_properties(deploy.failure_${kind} PROPERTIES RUN_SERIAL TRUE)
  endforeach()
  # Resume after a kill -9 and --respawn (lockstep): equal to an uninterrupted twin.
  foreach(kind launcher controller respawn respawn_limit)
    tdswitch_deploy_test(resume_${kind} resume 120 ${kind})
    set_tests_properties(deploy.resume_${kind} PROPERTIES RUN_SERIAL TRUE)
  endforeach()
  # Timing: alone on the machine.
  # CHECK GAME EPISODES HORIZON MIN_TICKS: at least 20 s of ticks for the latency (an episode may
  # end before its horizon), 10 s for LoopStats.
  tdswitch_deploy_test(loop_timing_hallway loop_timing 200 latency hallway 11 2 2000)
  tdswitch_deploy_test(loop_timing_territory loop_timing 200 latency territory 2 11 200)
  tdswitch_deploy_test(loop_stats_hallway loop_timing 120 loopstats hallway 5 2 1000)
  # The same latency check on a slower stack (the controller's sends delayed 1 ms by slow_send_shim)
  # must fail: this test passes only when it does.
  tdswitch_deploy_test(loop_timing_slow_stack loop_timing 120 latency-slow hallway 6 2 1000)
  set_tests_properties(deploy.loop_timing_hallway deploy.loop_timing_territory deploy.loop_stats_hallway
                       deploy.loop_timing_slow_stack PROPERTIES LABELS "dds;timing" RUN_SERIAL TRUE)
  set_property(TEST deploy.loop_timing_slow_stack APPEND PROPERTY ENVIRONMENT "SLOW_SEND_SHIM=$<TARGET_FILE:slow_send_shim>")
  # tdswitch-monitor against real-time launches (hz checks a rate: alone on the machine too).
  if(TARGET tdswitch-monitor)
    tdswitch_deploy_test(monitor_hallway monitor_hallway 90)
    tdswitch_deploy_test(monitor_territory monitor_territory 60)
    tdswitch_deploy_test(monitor_dash monitor_dash 60)
    set_tests_properties(deploy.monitor_hallway deploy.monitor_territory deploy.monitor_dash PROPERTIES RUN_SERIAL TRUE)
    # tdswitch-monitor serve: bad requests (no run), and the page in headless Chromium during and
    # after a lockstep run (skipped, 77, only without chromium/chromedriver; CI installs them).
    tdswitch_deploy_test(monitor_serve_requests monitor_serve_requests 240)
    tdswitch_deploy_test(monitor_serve_browser monitor_serve_browser 600)
    set_property(TEST deploy.monitor_serve_browser APPEND PROPERTY ENVIRONMENT "SHOTS=${CMAKE_BINARY_DIR}/test-output/monitor_serve")
    set_tests_properties(deploy.monitor_serve_browser PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()
tdswitch_cli_test(territory_learning 300)

# The FLL export (`tdswitch export --fll`), checked against fuzzylite itself (libfuzzylite-dev):
# the unit test on written policy files, fll_check (a helper, not a test) on a trained one.
if(TARGET fuzzylite::fuzzylite)
  tdswitch_unit_test(facl/fll_export_test.cpp)
  target_link_libraries(fll_export_test PRIVATE tdswitch_fll_export fuzzylite::fuzzylite)
  add_executable(fll_check facl/fll_check.cpp)
  set_target_properties(fll_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(fll_check PRIVATE tdswitch_fll_export fuzzylite::fuzzylite)
endif()
tdswitch_cli_test(fll_export 120)
# fuzzylite's own evaluation of the exported FLL: a test of its own, skipped (77) without fll_check.
add_test(NAME cli.fll_export_fuzzylite COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/fll_export_test.sh fuzzylite)
set_tests_properties(cli.fll_export_fuzzylite PROPERTIES LABELS cli TIMEOUT 120 SKIP_RETURN_CODE 77
                     ENVIRONMENT "TDSWITCH=$<TARGET_FILE:tdswitch>")
if(TARGET fll_check)
  set_property(TEST cli.fll_export_fuzzylite APPEND PROPERTY ENVIRONMENT "FLL_CHECK=$<TARGET_FILE:fll_check>")
endif()

# `tdswitch` links no DDS (the floors assembly, experiments, studies stand on the domain only).
add_test(NAME layout.no_dds_link COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layout/no_dds_link.sh $<TARGET_FILE:tdswitch>)
set_tests_properties(layout.no_dds_link PROPERTIES LABELS unit TIMEOUT 60)

# Tests this configuration does not build (inside the `if(TARGET ...)` blocks above: no DDS, no
# fuzzylite) are registered all the same, as NAME.not_built exiting 77, which ctest counts as a skip
# naming the source: a smaller build shows as skips, not as a shorter suite.
function(tdswitch_not_built_test name label what)
  add_test(NAME ${name}.not_built COMMAND sh -c "echo 'not built in this configuration: ${what}'; exit 77")
  set_tests_properties(${name}.not_built PROPERTIES LABELS ${label} SKIP_RETURN_CODE 77 TIMEOUT 10)
endfunction()
file(GLOB test_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS */*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(folder ${source} DIRECTORY)
  set(built FALSE)
  foreach(target ${name} ${folder}_${name})  # runtime/x_test.cpp builds runtime_x_test
    if(TARGET ${target})
      get_target_property(target_sources ${target} SOURCES)
      if(source IN_LIST target_sources)  # not assembly/config_test for runtime/config_test
        set(built TRUE)
      endif()
    endif()
  endforeach()
  if(NOT built)
    set(label unit)
    if(folder MATCHES "^(runtime|deploy|monitor)$")
      set(label dds)
    endif()
    tdswitch_not_built_test(${name} ${label} "tests/${source} (TDSWITCH_WITH_DDS=${TDSWITCH_WITH_DDS}, TDSWITCH_WITH_FUZZYLITE=${TDSWITCH_WITH_FUZZYLITE})")
  endif()
endforeach()
if(NOT TARGET tdswitch_runtime)
  file(GLOB deploy_scripts RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/deploy CONFIGURE_DEPENDS deploy/*_test.sh)
  foreach(script ${deploy_scripts})
    string(REGEX REPLACE "_test\\.sh$" "" name ${script})
    tdswitch_not_built_test(deploy.${name} dds "tests/deploy/${script} (no DDS runtime: TDSWITCH_WITH_DDS=${TDSWITCH_WITH_DDS})")
  endforeach()
endif()

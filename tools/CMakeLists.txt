# Plotting tool: tools/plot_run.py, installed into the runtime output directory as tdswitch-plot.
# configure_file makes CMake re-run (and re-copy) whenever plot_run.py changes.
set(TDSWITCH_PLOT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-plot)
configure_file(plot_run.py ${TDSWITCH_PLOT} COPYONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
                   GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# tools/tdswitch_plots.py: what the two below share (a module beside them: Python finds it in the
# script's own directory).
configure_file(tdswitch_plots.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch_plots.py COPYONLY)

# tools/plot_fig7.py: the territory's Fig. 7 (learned switch against learning off), as tdswitch-plot-fig7.
configure_file(plot_fig7.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-plot-fig7 COPYONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
                   GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# tools/plot_report.py: the figures of `tdswitch reproduce`, as tdswitch-plot-report.
configure_file(plot_report.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-plot-report COPYONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
                   GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# tools/plot_segments.py: runs of one LLP and seed side by side (TD std, success, switch state), as
# tdswitch-plot-segments.
configure_file(plot_segments.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-plot-segments COPYONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
                   GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# tools/paired_bootstrap.py: how large a difference between two modes of an evaluation is, as
# tdswitch-bootstrap.
configure_file(paired_bootstrap.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-bootstrap COPYONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
                   GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

if(TDSWITCH_BUILD_TESTS)
  # The top-level file calls enable_testing() only after this directory; enabling it here too
  # makes CMake write this directory's CTestTestfile (harmless if already enabled).
  enable_testing()
  add_test(NAME plot_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_run.sh ${TDSWITCH_PLOT})
  set_tests_properties(plot_run PROPERTIES LABELS "unit" TIMEOUT 60)
  add_test(NAME plot_fig7 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_fig7.sh
           ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-plot-fig7)
  set_tests_properties(plot_fig7 PROPERTIES LABELS "unit" TIMEOUT 60)
  add_test(NAME paired_bootstrap COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_paired_bootstrap.sh
           ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-bootstrap)
  set_tests_properties(paired_bootstrap PROPERTIES LABELS "unit" TIMEOUT 60)
endif()

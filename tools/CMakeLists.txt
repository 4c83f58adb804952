# The plot commands are small launchers (tools/launcher.py.in) of modules of the Python package
# tdswitch (python/tdswitch/plots/, bootstrap.py), which is copied into build/python/ at every build
# and installed with it (python/CMakeLists.txt). The plots need matplotlib, not the C++ core.
set(TDSWITCH_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)
add_custom_target(tdswitch_python_package ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/python/tdswitch ${TDSWITCH_PYTHON_BUILD_DIR}/tdswitch
  COMMENT "tdswitch Python package")
if(NOT DEFINED TDSWITCH_PYTHON)
  set(TDSWITCH_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python interpreter the tdswitch package is built for")
endif()
if(NOT DEFINED TDSWITCH_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${TDSWITCH_PYTHON} -c "import sys; print('%d.%d' % sys.version_info[:2])"
    OUTPUT_VARIABLE tdswitch_python_version OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(TDSWITCH_PYTHON_INSTALL_DIR lib/python${tdswitch_python_version}/site-packages CACHE STRING
      "Where the tdswitch package is installed, relative to the install prefix")
endif()
set(TDSWITCH_PLOT_PYTHON ${TDSWITCH_PYTHON})
# tdswitch-plot: one run (Fig. 4/6); -fig7: the territory's Fig. 7; -report: the figures of
# `tdswitch reproduce`; -segments: runs side by side; tdswitch-bootstrap: the paired bootstrap of an
# evaluation's modes; tdswitch-one-switch: what one switch on one LLP can give (spread, calm, hurt).
foreach(tool_module tdswitch-plot=plots.run tdswitch-plot-fig7=plots.fig7 tdswitch-plot-report=plots.report
                    tdswitch-plot-segments=plots.segments tdswitch-bootstrap=bootstrap
                    tdswitch-one-switch=one_switch)
  string(REPLACE "=" ";" pair ${tool_module})
  list(GET pair 0 TDSWITCH_TOOL)
  list(GET pair 1 TDSWITCH_MODULE)
  configure_file(launcher.py.in ${CMAKE_CURRENT_BINARY_DIR}/${TDSWITCH_TOOL} @ONLY)
  file(COPY ${CMAKE_CURRENT_BINARY_DIR}/${TDSWITCH_TOOL} DESTINATION ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/${TDSWITCH_TOOL} DESTINATION bin)
endforeach()
set(TDSWITCH_PLOT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-plot)
if(NOT TDSWITCH_WITH_PYTHON)  # the package's pure-Python part still installs, for the plots
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/tdswitch DESTINATION ${TDSWITCH_PYTHON_INSTALL_DIR} PATTERN __pycache__ EXCLUDE)
endif()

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
  add_test(NAME one_switch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_one_switch.sh
           ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-one-switch)
  set_tests_properties(one_switch PROPERTIES LABELS "unit" TIMEOUT 60)
endif()

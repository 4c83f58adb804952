# The Python package tdswitch (docs/python.md): python/tdswitch/ (pure Python, copied into
# build/python/tdswitch/ at every build) and python/src/ (the pybind11 module tdswitch._core over
# the DDS-free floors: assembly, experiments, studies and the domain below them).
#
# The interpreter is chosen on purpose, not found: TDSWITCH_PYTHON (default /usr/bin/python3, Debian's,
# which has python3-numpy; the python3 first on PATH may be another one without it).
set(TDSWITCH_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python interpreter the tdswitch package is built for")
# (tools/ also reads it, for the plot commands' first line.)

execute_process(COMMAND ${TDSWITCH_PYTHON} -c
  "import sys, sysconfig; print(sysconfig.get_paths()['include']); print('%d.%d' % sys.version_info[:2])"
  OUTPUT_VARIABLE tdswitch_python_info RESULT_VARIABLE tdswitch_python_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT tdswitch_python_rc EQUAL 0)
  message(FATAL_ERROR "TDSWITCH_PYTHON=${TDSWITCH_PYTHON} does not run; give an interpreter with "
                      "-DTDSWITCH_PYTHON=/path/to/python3, or -DTDSWITCH_WITH_PYTHON=OFF")
endif()
string(REPLACE "\n" ";" tdswitch_python_info "${tdswitch_python_info}")
list(GET tdswitch_python_info 0 tdswitch_python_include)
list(GET tdswitch_python_info 1 tdswitch_python_version)
if(NOT EXISTS ${tdswitch_python_include}/Python.h)
  message(FATAL_ERROR "TDSWITCH_PYTHON=${TDSWITCH_PYTHON} (Python ${tdswitch_python_version}) has no headers "
                      "(no ${tdswitch_python_include}/Python.h): install python3-dev for it, or give another "
                      "interpreter with -DTDSWITCH_PYTHON=..., or -DTDSWITCH_WITH_PYTHON=OFF")
endif()
execute_process(COMMAND ${TDSWITCH_PYTHON} -c "import numpy; print(numpy.__version__)"
  OUTPUT_VARIABLE tdswitch_numpy_version RESULT_VARIABLE tdswitch_numpy_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT tdswitch_numpy_rc EQUAL 0)
  message(FATAL_ERROR "TDSWITCH_PYTHON=${TDSWITCH_PYTHON} (Python ${tdswitch_python_version}) has no numpy: "
                      "install python3-numpy (Debian's python3) or numpy into that interpreter, or give another "
                      "with -DTDSWITCH_PYTHON=..., or -DTDSWITCH_WITH_PYTHON=OFF")
endif()

set(Python_EXECUTABLE ${TDSWITCH_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(Python ${tdswitch_python_version} EXACT REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# Where `cmake --install build --prefix P` puts the package: P/lib/pythonX.Y/site-packages, which
# that interpreter reads for P=~/.local (its user site) and for a venv's prefix.
set(TDSWITCH_PYTHON_INSTALL_DIR lib/python${tdswitch_python_version}/site-packages CACHE STRING
    "Where the tdswitch package is installed, relative to the install prefix")

set(TDSWITCH_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(tdswitch_python_core MODULE src/module.cpp src/bind_config.cpp src/bind_game.cpp
  src/bind_agents.cpp src/bind_switches.cpp src/switch_factory.cpp src/bind_runs.cpp src/user_game.cpp)
set_target_properties(tdswitch_python_core PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${TDSWITCH_PYTHON_BUILD_DIR}/tdswitch)
target_link_libraries(tdswitch_python_core PRIVATE tdswitch_studies tdswitch_cli fmt::fmt)

# The pure-Python part is copied next to the module by tools/ (tdswitch_python_package).
add_dependencies(tdswitch_python_core tdswitch_python_package)

install(DIRECTORY tdswitch DESTINATION ${TDSWITCH_PYTHON_INSTALL_DIR} PATTERN __pycache__ EXCLUDE)
install(TARGETS tdswitch_python_core LIBRARY DESTINATION ${TDSWITCH_PYTHON_INSTALL_DIR}/tdswitch)

# The module is a shared object: the static libraries it links are compiled position-independent.
foreach(lib tdswitch_facl tdswitch_plant tdswitch_controllers tdswitch_switch tdswitch_assembly tdswitch_experiments
            tdswitch_studies tdswitch_cli)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()

# pytest (python3-pytest), one ctest test per python/tests/test_*.py, run by the chosen interpreter
# against the build's package. Without pytest for that interpreter each is a skip (exit 77).
if(TDSWITCH_BUILD_TESTS)
  enable_testing()
  execute_process(COMMAND ${TDSWITCH_PYTHON} -c "import pytest" RESULT_VARIABLE tdswitch_pytest_rc OUTPUT_QUIET ERROR_QUIET)
  file(GLOB tdswitch_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${tdswitch_python_tests})
    get_filename_component(name ${test_file} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    if(tdswitch_pytest_rc EQUAL 0)
      add_test(NAME python.${name} COMMAND ${TDSWITCH_PYTHON} -m pytest -q -s -p no:cacheprovider ${test_file})
    else()
      add_test(NAME python.${name} COMMAND sh -c "echo 'skipped: no pytest for ${TDSWITCH_PYTHON} (python3-pytest)'; exit 77")
    endif()
    set_tests_properties(python.${name} PROPERTIES LABELS "python" TIMEOUT 900 SKIP_RETURN_CODE 77
      ENVIRONMENT "PYTHONPATH=${TDSWITCH_PYTHON_BUILD_DIR};TDSWITCH_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};MPLBACKEND=Agg")
  endforeach()
endif()

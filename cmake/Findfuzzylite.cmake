# fuzzylite (Debian: libfuzzylite-dev) ships neither a CMake config nor a usable version in its
# pkg-config file, so find the header and the shared library directly.
# Defines fuzzylite_FOUND and the imported target fuzzylite::fuzzylite.
find_path(fuzzylite_INCLUDE_DIR NAMES fl/Headers.h)
find_library(fuzzylite_LIBRARY NAMES fuzzylite)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(fuzzylite REQUIRED_VARS fuzzylite_LIBRARY fuzzylite_INCLUDE_DIR
  REASON_FAILURE_MESSAGE "install libfuzzylite-dev (scripts/quickstart.sh does) or configure with -DTDSWITCH_WITH_FUZZYLITE=OFF")

if(fuzzylite_FOUND AND NOT TARGET fuzzylite::fuzzylite)
  add_library(fuzzylite::fuzzylite UNKNOWN IMPORTED)
  set_target_properties(fuzzylite::fuzzylite PROPERTIES
    IMPORTED_LOCATION "${fuzzylite_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${fuzzylite_INCLUDE_DIR}")
endif()
mark_as_advanced(fuzzylite_INCLUDE_DIR fuzzylite_LIBRARY)

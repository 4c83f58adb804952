#pragma once
// The git commit the executable was built from ("<sha>-dirty" with uncommitted changes, "unknown"
// outside a checkout), for the reports that must name the code that produced them, and the
// project's version (CMakeLists.txt, project(VERSION)): what every executable's --version prints.
// Defined in a file the build writes (cmake/source_commit.cmake).

namespace tdswitch::assembly {

const char* source_commit();
const char* project_version();

}  // namespace tdswitch::assembly

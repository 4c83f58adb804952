#pragma once
// The git commit the executable was built from ("<sha>-dirty" with uncommitted changes, "unknown"
// outside a checkout), for the reports that must name the code that produced them. Defined in a
// file the build writes (cmake/source_commit.cmake).

namespace tdswitch::app {

const char* source_commit();

}  // namespace tdswitch::app

#pragma once
// The page of `tdswitch-monitor serve` and its own script (monitor/web/index.html, app.js), built
// into the binary so that the server needs no installed page.
namespace tdswitch::monitor {
extern const char* const kIndexHtml;
extern const char* const kAppJs;
}  // namespace tdswitch::monitor

#pragma once
// What every fuzz target (tests/<folder>/*_fuzz.cpp) checks besides "no crash": a broken invariant
// aborts, in Release builds too (assert vanishes under NDEBUG), so that libFuzzer keeps the input as
// a crash and the ctest replay fails on it. docs/fuzzing.md lists the targets and their invariants.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace tdswitch::fuzz {

[[noreturn]] inline void fail(const char* what, const char* file, int line, const std::string& detail) {
  std::fprintf(stderr, "fuzz invariant broken: %s (%s:%d)%s%s\n", what, file, line, detail.empty() ? "" : ": ",
               detail.c_str());
  std::abort();
}

// An error of a documented type must say what went wrong in one bounded line: a refused input of
// megabytes must not come back as a message of megabytes.
inline constexpr std::size_t kMaxMessage = 600;

}  // namespace tdswitch::fuzz

#define TDSWITCH_FUZZ_CHECK(cond, detail)                                             \
  do {                                                                                \
    if (!(cond)) ::tdswitch::fuzz::fail(#cond, __FILE__, __LINE__, (detail));         \
  } while (0)

// The message of a refused input: not empty, one line, at most kMaxMessage characters.
#define TDSWITCH_FUZZ_CHECK_MESSAGE(error)                                                                  \
  do {                                                                                                      \
    const std::string message_ = (error).what();                                                           \
    TDSWITCH_FUZZ_CHECK(!message_.empty(), "empty error message");                                         \
    TDSWITCH_FUZZ_CHECK(message_.size() <= ::tdswitch::fuzz::kMaxMessage,                                  \
                        std::to_string(message_.size()) + " characters: " + message_.substr(0, 200));      \
    TDSWITCH_FUZZ_CHECK(message_.find('\n') == std::string::npos, "a message of several lines: " + message_); \
  } while (0)

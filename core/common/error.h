// Error types thrown at the boundaries of aerosens (configs, files, command-line input).
//
// InputError means the user gave something invalid (exit code 2); JobError means a valid job failed
// (exit code 1), the environment failures included: an output that cannot be created or written
// (a missing or read-only directory, a path under a regular file, a full disk, an I/O error), in
// every command. Inside per-step loops nothing throws: estimators report a status instead.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>

namespace aerosens {

// Bad input: a config key, a file, a column, a command-line value. The message names where.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A valid job that could not be completed (solver failure, all runs diverged, an output that cannot
// be written). The message says what was left behind.
class JobError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Exit codes shared by every command (0 success, 1 failed job or environment failure, 2 bad usage
// or input).
inline constexpr int kExitOk = 0;
inline constexpr int kExitJobFailed = 1;
inline constexpr int kExitBadInput = 2;

// The exit code for a caught exception: kExitBadInput for an InputError, else kExitJobFailed
// (for code that must pass the code on before rethrowing, e.g. to the other MPI ranks).
inline int ExitCodeOf(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError&) {
    return kExitBadInput;
  } catch (...) {
    return kExitJobFailed;
  }
}

}  // namespace aerosens

#pragma once
/// millsim's exit codes, the only place they are spelled (docs/architecture.md#exit-codes): what
/// the command returns, summary.json's `exit_code` and a sweep variant's record. Library code
/// throws the typed errors of millsim/error.hpp; exit_code_of maps one to its code.
#include <millsim/export.hpp>

#include <exception>
#include <string>

namespace millsim {

enum class ExitCode : int {
  ok = 0,
  other = 1,        ///< any other failure (a file that cannot be written, a bug)
  input = 2,        ///< bad input: InputError (file, line, key, what was expected)
  numerical = 3,    ///< a numerical failure: NumericalError, or a liner update's GeometryError
  interrupted = 4,  ///< stopped by SIGTERM or SIGINT with a checkpoint to resume from: InterruptedError
};

constexpr int to_int(ExitCode code) { return static_cast<int>(code); }

/// What a sweep's tables write for a variant without a code yet (running, or no record).
inline constexpr int no_exit_code = -1;

/// The code an int stands for (as read back from summary.json or a child process); codes
/// millsim never writes read as ExitCode::other.
MILLSIM_API ExitCode exit_code_from_int(int code);

/// The code the CLI returns for an exception that ended a command.
MILLSIM_API ExitCode exit_code_of(const std::exception& error);

}  // namespace millsim

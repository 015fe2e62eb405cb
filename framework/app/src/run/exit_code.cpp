#include <millsim/app/run/exit_code.hpp>
#include <millsim/app/wear/liner_update.hpp>
#include <millsim/error.hpp>

namespace millsim {

ExitCode exit_code_from_int(int code) {
  switch (code) {
    case to_int(ExitCode::ok): return ExitCode::ok;
    case to_int(ExitCode::input): return ExitCode::input;
    case to_int(ExitCode::numerical): return ExitCode::numerical;
    case to_int(ExitCode::interrupted): return ExitCode::interrupted;
    default: return ExitCode::other;
  }
}

ExitCode exit_code_of(const std::exception& error) {
  if (dynamic_cast<const InputError*>(&error)) return ExitCode::input;
  if (dynamic_cast<const NumericalError*>(&error)) return ExitCode::numerical;
  // a wear study's liner update: the steps' numbers, not the input, broke it
  if (dynamic_cast<const GeometryError*>(&error)) return ExitCode::numerical;
  if (dynamic_cast<const InterruptedError*>(&error)) return ExitCode::interrupted;
  return ExitCode::other;
}

}  // namespace millsim

#pragma once
/// Typed errors of the kernel. Library code throws these; the CLI maps them to exit codes
/// (InputError: 2, NumericalError: 3, InterruptedError: 4, anything else: 1).
#include <millsim/export.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace millsim {

/// Where a value came from: a file position (1-based) or a command-line override.
struct MILLSIM_API SourceLocation {
  std::string file;
  int line = 0;    ///< 1-based; 0 when unknown
  int column = 0;  ///< 1-based; 0 when unknown
  std::string str() const;
};

/// One problem found in the input.
struct MILLSIM_API Diagnostic {
  SourceLocation where;
  std::string key;      ///< dotted key path, e.g. "time.dt"
  std::string message;  ///< what was expected and what was found
  std::string str() const;
};

/// Collects every problem of an input in one pass, so a user sees them all at once.
class MILLSIM_API Diagnostics {
 public:
  void add(SourceLocation where, std::string key, std::string message);
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  /// Throws InputError listing every diagnostic, if there is any.
  void throw_if_any() const;

 private:
  std::vector<Diagnostic> items_;
};

/// Bad input: scenario, parameters, files, plugin selection. Exit code 2.
class MILLSIM_API InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message);
  explicit InputError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// A plugin library that cannot be used (missing symbol, API mismatch, duplicate name). Exit 2.
class MILLSIM_API PluginError : public InputError {
 public:
  using InputError::InputError;
};

/// A builder asked for a parameter that is missing or whose value failed validation (and has no
/// default to stand in): its error is already in the validator's Diagnostics, which the loader
/// reports instead of this (reporting_diagnostics). Exit code 2.
class MILLSIM_API InvalidParameterError : public InputError {
 public:
  using InputError::InputError;
};

/// Runs `read`, which validates blocks into `diagnostics`. Where it asks for a parameter without a
/// valid value (InvalidParameterError), the diagnostics collected so far are thrown instead: they
/// hold that value's own error (file, line, key, what was expected).
template <class Read>
auto reporting_diagnostics(const Diagnostics& diagnostics, Read&& read) {
  try {
    return read();
  } catch (const InvalidParameterError&) {
    diagnostics.throw_if_any();
    throw;
  }
}

/// The simulation became numerically invalid (NaN, runaway overlap or energy). Exit code 3.
class MILLSIM_API NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run stopped by SIGTERM or SIGINT after writing a checkpoint to resume from. Exit code 4.
class MILLSIM_API InterruptedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InputError unless `file` is a regular file this process can read: "<file>: <what>
/// not found", "... is a folder, not a file", "... cannot be read (permissions?)".
MILLSIM_API void require_readable_file(const std::filesystem::path& file, const std::string& what = "file");

}  // namespace millsim

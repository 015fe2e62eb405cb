#include <millsim/error.hpp>

#include <fstream>

#include <sstream>

namespace millsim {

std::string SourceLocation::str() const {
  std::ostringstream out;
  out << (file.empty() ? "<input>" : file);
  if (line > 0) out << ':' << line << ':' << column;
  return out.str();
}

std::string Diagnostic::str() const {
  std::string text = where.str() + ": ";
  if (!key.empty()) text += key + ": ";
  return text + message;
}

void Diagnostics::add(SourceLocation where, std::string key, std::string message) {
  items_.push_back({std::move(where), std::move(key), std::move(message)});
}

void Diagnostics::throw_if_any() const {
  if (!items_.empty()) throw InputError(items_);
}

namespace {
std::string join_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const auto& d : diagnostics) {
    if (!text.empty()) text += '\n';
    text += d.str();
  }
  return text;
}
}  // namespace

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

void require_readable_file(const std::filesystem::path& file, const std::string& what) {
  std::error_code error;
  const auto status = std::filesystem::status(file, error);
  if (!std::filesystem::exists(status)) throw InputError(file.string() + ": " + what + " not found");
  if (std::filesystem::is_directory(status)) throw InputError(file.string() + ": a folder, not a " + what);
  if (!std::filesystem::is_regular_file(status)) throw InputError(file.string() + ": not a regular file (a " + what + " expected)");
  if (!std::ifstream(file)) throw InputError(file.string() + ": " + what + " cannot be read (permissions?)");
}

}  // namespace millsim

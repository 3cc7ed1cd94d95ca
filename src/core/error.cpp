#include "touchtrack/core/error.h"

namespace touchtrack {

Error FileError(const std::filesystem::path& file, std::string_view what) {
  return Error(file.string() + ": " + std::string(what));
}

Error FieldError(const std::filesystem::path& file, std::string_view field, std::string_view what) {
  return Error(file.string() + ": " + std::string(field) + ": " + std::string(what));
}

}  // namespace touchtrack

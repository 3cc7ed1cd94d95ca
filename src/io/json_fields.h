// Reading the fields of a JSON object from one of our files (private to io): every accessor
// names the file and the field it reads in its error (FieldError), and what was expected.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "touchtrack/core/error.h"
#include "touchtrack/core/image.h"

namespace touchtrack {

class JsonFields {
 public:
  // `field`: where `object` sits in the file ("zones[2]"), prefixed to each key; "" at the top.
  JsonFields(const std::filesystem::path& file, const nlohmann::json& object, std::string field)
      : file_(file), object_(object), field_(std::move(field)) {}

  [[nodiscard]] std::string Name(const char* key) const { return field_.empty() ? key : field_ + ": " + key; }
  [[nodiscard]] bool Has(const char* key) const { return object_.contains(key); }

  [[nodiscard]] const nlohmann::json& Get(const char* key, const std::string& expected) const {
    const auto it = object_.find(key);
    if (it == object_.end()) throw FieldError(file_, Name(key), "missing; expected " + expected);
    return *it;
  }

  [[nodiscard]] bool Bool(const char* key) const {
    const nlohmann::json& value = Get(key, "true or false");
    if (!value.is_boolean()) throw FieldError(file_, Name(key), "expected true or false");
    return value.get<bool>();
  }

  [[nodiscard]] std::int64_t Integer(const char* key, std::int64_t min_value, std::int64_t max_value) const {
    const std::string expected = "an integer in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "]";
    const nlohmann::json& value = Get(key, expected);
    if (!value.is_number_integer()) throw FieldError(file_, Name(key), "expected " + expected);
    const bool huge = value.is_number_unsigned() &&
                      value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
    const std::int64_t number = huge ? std::numeric_limits<std::int64_t>::max() : value.get<std::int64_t>();
    if (number < min_value || number > max_value) {
      throw FieldError(file_, Name(key), std::to_string(number) + " is out of range; expected " + expected);
    }
    return number;
  }

  [[nodiscard]] int Int(const char* key, int min_value, int max_value) const {
    return static_cast<int>(Integer(key, min_value, max_value));
  }

  [[nodiscard]] double Number(const char* key, const char* unit) const {
    const std::string expected = std::string("a finite number") + unit;
    const nlohmann::json& value = Get(key, expected);
    if (!value.is_number() || !std::isfinite(value.get<double>())) throw FieldError(file_, Name(key), "expected " + expected);
    return value.get<double>();
  }

  // A length in millimetres, as metres.
  [[nodiscard]] float Mm(const char* key) const { return static_cast<float>(Number(key, " (mm)") * 0.001); }

  [[nodiscard]] std::string String(const char* key) const {
    const nlohmann::json& value = Get(key, "a string");
    if (!value.is_string()) throw FieldError(file_, Name(key), "expected a string");
    return value.get<std::string>();
  }

  // Three finite numbers, scaled (0.001 for mm → m).
  [[nodiscard]] Eigen::Vector3f Vector(const char* key, double scale, const char* unit) const {
    const std::string expected = std::string("an array of 3 finite numbers") + unit;
    return VectorFrom(Get(key, expected), key, scale, expected);
  }

  // `value` (the field `key`, or null where it may be) as Vector reads it.
  [[nodiscard]] Eigen::Vector3f VectorFrom(const nlohmann::json& value, const char* key, double scale,
                                           const std::string& expected) const {
    if (!value.is_array() || value.size() != 3) throw FieldError(file_, Name(key), "expected " + expected);
    Eigen::Vector3f out;
    for (std::size_t i = 0; i < 3; ++i) {
      const nlohmann::json& element = value[i];
      if (!element.is_number() || !std::isfinite(element.get<double>())) {
        throw FieldError(file_, Name(key), "expected " + expected);
      }
      out[static_cast<Eigen::Index>(i)] = static_cast<float>(element.get<double>() * scale);
    }
    return out;
  }

  [[nodiscard]] const nlohmann::json& Array(const char* key) const {
    const nlohmann::json& value = Get(key, "an array");
    if (!value.is_array()) throw FieldError(file_, Name(key), "expected an array");
    return value;
  }

  [[nodiscard]] Rgb8 Color(const char* key) const {
    const std::string expected = "an array of 3 integers in [0, 255] (r, g, b)";
    const nlohmann::json& value = Get(key, expected);
    if (!value.is_array() || value.size() != 3) throw FieldError(file_, Name(key), "expected " + expected);
    std::array<std::uint8_t, 3> channels{};
    for (std::size_t i = 0; i < 3; ++i) {
      const nlohmann::json& element = value[i];
      if (!element.is_number_integer() || element.get<std::int64_t>() < 0 || element.get<std::int64_t>() > 255) {
        throw FieldError(file_, Name(key), "expected " + expected);
      }
      channels[i] = static_cast<std::uint8_t>(element.get<std::int64_t>());
    }
    return {channels[0], channels[1], channels[2]};
  }

 private:
  const std::filesystem::path& file_;
  const nlohmann::json& object_;
  std::string field_;
};

}  // namespace touchtrack

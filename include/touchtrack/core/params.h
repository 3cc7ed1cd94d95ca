// Parameters describe themselves (CONVENTIONS.md §4–5, after libpointmatcher).
//
// Every stage has one Params struct with a default and a one-line doc on every field. The
// struct lists its fields once, in a member template, and everything else (printing with
// `touchtrack params`, setting from a config file or flag, range checks) is derived:
//
//   struct UnprojectParams {
//     static constexpr std::string_view kStage = "scene.unproject";
//     float min_depth_m = 0.3F;
//     template <class Visitor> void VisitFields(Visitor& v) {
//       v("min_depth_m", min_depth_m, ParamRange{0.0, 10.0}, "nearer depth is dropped");
//     }
//   };
//
// Config keys equal the field names; an unknown key or an out-of-range value is an Error.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "touchtrack/core/error.h"

namespace touchtrack {

// Closed range of valid values; bool fields ignore it.
struct ParamRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

struct ParamInfo {
  std::string stage;          // e.g. "scene.unproject"
  std::string name;           // field name = config key
  std::string type;           // "float", "double", "int", "uint64", "bool"
  std::string default_value;  // as text
  std::string range;          // "[0, 10]", "[1, inf)", or "true|false"
  std::string doc;            // one line: what it does and its trade-off
};

namespace params_detail {

template <typename T>
std::string TypeName() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_same_v<T, float>) return "float";
  else if constexpr (std::is_same_v<T, double>) return "double";
  else if constexpr (std::is_same_v<T, std::uint64_t>) return "uint64";
  else if constexpr (std::is_integral_v<T>) return "int";
  else static_assert(sizeof(T) == 0, "unsupported parameter type");
}

template <typename T>
std::string ValueText(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else {
    std::ostringstream out;
    out << value;
    return out.str();
  }
}

inline std::string BoundText(double bound) {
  if (std::isinf(bound)) return "inf";
  std::ostringstream out;
  out << bound;
  return out.str();
}

inline std::string RangeText(const ParamRange& range) {
  // Appended piece by piece: GCC 12 misreads a chain of + here as an overlapping copy (-Wrestrict).
  std::string text = std::isinf(range.min) ? "(-inf" : "[";
  if (!std::isinf(range.min)) text.append(BoundText(range.min));
  text.append(", ");
  text.append(std::isinf(range.max) ? "inf)" : BoundText(range.max).append("]"));
  return text;
}

// Parses `text` as T; false when it is not a whole value of that type.
template <typename T>
bool ParseValue(std::string_view text, T& out) {
  if constexpr (std::is_same_v<T, bool>) {
    if (text == "true" || text == "1") { out = true; return true; }
    if (text == "false" || text == "0") { out = false; return true; }
    return false;
  } else if constexpr (std::is_floating_point_v<T>) {
    // std::from_chars for floats is in libstdc++ 11+.
    const auto* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, out);
    return ec == std::errc{} && ptr == end && std::isfinite(out);
  } else {
    const auto* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, out);
    return ec == std::errc{} && ptr == end;
  }
}

// Whether `value` lies in `range`, NaN never. A float is compared with the bounds rounded to
// float: the text "0.2" gives 0.2F, above the double 0.2 a range is written with.
template <typename T>
bool InRange(T value, const ParamRange& range) {
  if constexpr (std::is_floating_point_v<T>) {
    return value >= static_cast<T>(range.min) && value <= static_cast<T>(range.max);
  } else {
    const auto as_double = static_cast<double>(value);
    return as_double >= range.min && as_double <= range.max;
  }
}

struct Describer {
  std::string stage;
  std::vector<ParamInfo>* out;
  template <typename T>
  void operator()(std::string_view name, T& field, ParamRange range, std::string_view doc) {
    out->push_back({stage, std::string(name), TypeName<T>(), ValueText(field),
                    std::is_same_v<T, bool> ? "true|false" : RangeText(range), std::string(doc)});
  }
};

struct Setter {
  std::string_view stage;
  std::string_view name;
  std::string_view value;
  std::string_view source;  // file or flag the value came from, for the message
  bool found = false;
  template <typename T>
  void operator()(std::string_view field_name, T& field, ParamRange range, std::string_view) {
    if (field_name != name) return;
    found = true;
    const std::string where = std::string(source) + ": " + std::string(stage) + "." + std::string(name);
    T parsed{};
    if (!ParseValue(value, parsed)) {
      throw Error(where + ": '" + std::string(value) + "' is not a valid " + TypeName<T>() + " value");
    }
    if constexpr (!std::is_same_v<T, bool>) {
      if (!InRange(parsed, range)) {
        throw Error(where + ": " + std::string(value) + " is out of range; expected a value in " +
                    RangeText(range));
      }
    }
    field = parsed;
  }
};

struct RangeChecker {
  std::string_view stage;
  template <typename T>
  void operator()(std::string_view name, T& field, ParamRange range, std::string_view) {
    if constexpr (!std::is_same_v<T, bool>) {
      if (!InRange(field, range)) {
        throw Error(std::string(stage) + "." + std::string(name) + ": " + ValueText(field) +
                    " is out of range; expected a value in " + RangeText(range));
      }
    }
  }
};

}  // namespace params_detail

// Every field of `params` with its current value as the default.
template <typename Params>
std::vector<ParamInfo> DescribeParams(Params params = {}) {
  std::vector<ParamInfo> out;
  params_detail::Describer describer{std::string(Params::kStage), &out};
  params.VisitFields(describer);
  return out;
}

// Throws Error "<stage>.<name>: <value> is out of range; expected a value in <range>" for
// the first field outside its range (for Params set in code rather than through SetParam).
template <typename Params>
void CheckParamRanges(Params params) {
  params_detail::RangeChecker checker{Params::kStage};
  params.VisitFields(checker);
}

// Sets the field called `name` from its text form. Throws Error naming `source`, the stage,
// the field and the expected type or range when the name is unknown or the value is bad.
template <typename Params>
void SetParam(Params& params, std::string_view name, std::string_view value, std::string_view source) {
  params_detail::Setter setter{Params::kStage, name, value, source};
  params.VisitFields(setter);
  if (!setter.found) {
    std::string known;
    for (const ParamInfo& info : DescribeParams(params)) known += (known.empty() ? "" : ", ") + info.name;
    throw Error(std::string(source) + ": " + std::string(Params::kStage) + "." + std::string(name) +
                ": unknown parameter; expected one of " + known);
  }
}

}  // namespace touchtrack

// Configuration structs list their fields once, in a field visitor beside the struct:
//
//   template <ConfigOf<GimbalConfig> C, class V>
//   void VisitFields(C& c, V& v) {
//     v("pan_limit_deg", c.pan_limit_deg, Above(0.0, 180.0));
//     v("tilt_min_deg", c.tilt_min_deg, Range(-90.0, 90.0), NoMoreThan(c.tilt_max_deg));
//     ...
//   }
//
// Each call names a field as it is spelt in YAML, the field, and the checks of its valid range
// (field_checks.h). A field may be a number, a bool, a string, an enum with a name table
// (enum_names.h), a string-keyed std::map, or another struct with a VisitFields (a nested
// mapping). C is the struct or the const struct, so one visitor serves the reader (yaml_config.h),
// the writer and the validation below. A visitor may visit fields conditionally on fields
// visited before it (the channel's model kinds): the reader reads them in order.
#pragma once

#include <concepts>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "agents/core/base/config_error.h"
#include "agents/core/base/enum_names.h"
#include "agents/core/base/field_checks.h"

namespace datri {

// `C` is `T` or `const T`: the first parameter of a VisitFields.
template <class C, class T>
concept ConfigOf = std::same_as<std::remove_const_t<C>, T>;

namespace config_detail {
struct AnyVisitor {
  template <class... A>
  void operator()(A&&...) {}
};
template <class T>
struct IsStringMap : std::false_type {};
template <class V>
struct IsStringMap<std::map<std::string, V>> : std::true_type {};
}  // namespace config_detail

// A struct with a field visitor (found by argument-dependent lookup in the struct's namespace).
template <class T>
concept Visitable = requires(T& t, config_detail::AnyVisitor& v) { VisitFields(t, v); };

template <class T>
concept StringMap = config_detail::IsStringMap<std::remove_const_t<T>>::value;

template <Visitable T>
void ValidateFields(const T& config, std::string_view path);

// Runs every field's checks with its full dotted path; nested structs are validated first, then
// the checks attached to them. Enum values outside their name table are rejected.
class FieldValidator {
 public:
  explicit FieldValidator(std::string_view path) : path_(path) {}

  template <class T, class... Checks>
  void operator()(std::string_view key, const T& field, const Checks&... checks) {
    const std::string p = JoinPath(path_, key);
    if constexpr (Visitable<T>) {
      ValidateFields(field, p);
    } else if constexpr (NamedEnum<T>) {
      if (!IsNamed(field))
        throw ConfigError(p, "unknown value " +
                                 std::to_string(static_cast<long long>(field)) +
                                 " (expected one of " + EnumNameList<T>() + ")");
    }
    (checks(std::string_view(p), field), ...);
  }

 private:
  std::string path_;
};

// Throws ConfigError naming the first invalid field as path + "." + its dotted name.
template <Visitable T>
void ValidateFields(const T& config, std::string_view path) {
  FieldValidator v(path);
  VisitFields(config, v);
}

namespace config_detail {
// Collects the names of the visited fields and, for those that are structs, the names of their
// own fields.
class NameCollector {
 public:
  template <class T, class... Checks>
  void operator()(std::string_view key, const T&, const Checks&...);
  std::vector<std::string> names;
  std::vector<std::pair<std::string, std::vector<std::string>>> sections;
};
}  // namespace config_detail

// The YAML keys of a struct's fields, in visiting order (from its defaults: a field visited only
// under some setting of another is listed when the defaults visit it).
template <Visitable T>
std::vector<std::string> FieldNames() {
  const T defaults{};
  config_detail::NameCollector c;
  VisitFields(defaults, c);
  return c.names;
}

// The sections of a configuration file whose root is T: each field of T that is itself a struct,
// with the names of its fields ({"env", {"num_agents", "dt_s", ...}}, {"system", {...}}).
template <Visitable T>
std::vector<std::pair<std::string, std::vector<std::string>>> SectionsOf() {
  const T defaults{};
  config_detail::NameCollector c;
  VisitFields(defaults, c);
  return c.sections;
}

template <class T, class... Checks>
void config_detail::NameCollector::operator()(std::string_view key, const T&, const Checks&...) {
  names.emplace_back(key);
  if constexpr (Visitable<T>) sections.emplace_back(std::string(key), FieldNames<T>());
}

}  // namespace datri

#pragma once
// Configuration convention, used by every module.
//
// Each tunable is a field of a config struct with a named default, documented once: in the
// struct's visit() list, which names the field as it appears in YAML and says what it is, with
// its unit. Readers (formats/yaml_config.hpp) and writers walk that list, so a YAML override,
// a dump of the defaults and the documentation cannot drift apart.
//
//   struct GaitConfig {
//     double frequency = 2.5;  // default lives on the field
//     template <class V> void visit(V& v) {
//       v("frequency", frequency, "trot cycle frequency, Hz");
//     }
//   };
//
// Field types a visitor must accept: bool, int, double, std::string, Eigen::Vector2d,
// Eigen::Vector3d, std::vector<double>, and nested structs that have visit() themselves.

#include <Eigen/Core>
#include <concepts>
#include <string_view>
#include <type_traits>

namespace stepaside {

/// A visitor that ignores everything; lets `Visitable` be checked without a real reader.
struct NullFieldVisitor {
  template <class T>
  void operator()(std::string_view, T&, std::string_view) {}
};

/// A config struct. Eigen matrices have a visit() of their own (coefficient visitors), so they
/// are excluded explicitly: they are leaf values here.
template <class T>
concept Visitable = requires(T& t, NullFieldVisitor& v) { t.visit(v); } &&
                    !std::is_base_of_v<Eigen::EigenBase<T>, T>;

}  // namespace stepaside

// Internal: a planner's tunable parameters declared once, as a table of fields (name,
// the member of the parameter struct that holds it, default, bounds); the ParamSpec
// list, the struct's default values, fromVector and toVector all follow from it.
#pragma once

#include <cstddef>
#include <vector>

#include "appld/param_spec.hpp"

namespace appld {

// Exactly one of `real` and `whole` is set; `whole` makes the parameter an integer.
template <typename P>
struct ParamField {
  const char* name;
  double P::*real;
  int P::*whole;
  double default_value;
  double lower;
  double upper;
};

template <typename P>
constexpr ParamField<P> realParam(const char* name, double P::*member, double default_value,
                                  double lower, double upper) {
  return {name, member, nullptr, default_value, lower, upper};
}

template <typename P>
constexpr ParamField<P> intParam(const char* name, int P::*member, int default_value, int lower,
                                 int upper) {
  return {name,
          nullptr,
          member,
          static_cast<double>(default_value),
          static_cast<double>(lower),
          static_cast<double>(upper)};
}

template <typename P, std::size_t N>
std::vector<ParamSpec> specOf(const ParamField<P> (&fields)[N]) {
  std::vector<ParamSpec> spec;
  for (const ParamField<P>& f : fields) {
    spec.push_back({f.name, f.default_value, f.lower, f.upper, f.whole != nullptr});
  }
  return spec;
}

// Sets every field of `p` from `values` in table order; the caller validates them.
template <typename P, std::size_t N>
void assignFields(P& p, const ParamField<P> (&fields)[N], const double* values) {
  for (std::size_t i = 0; i < N; ++i) {
    if (fields[i].whole != nullptr) {
      p.*fields[i].whole = static_cast<int>(values[i]);
    } else {
      p.*fields[i].real = values[i];
    }
  }
}

// `values` checked against `spec` (the table's), as a P.
template <typename P, std::size_t N>
P fromValues(const ParamField<P> (&fields)[N], const std::vector<ParamSpec>& spec,
             const std::vector<double>& values) {
  validateParams(spec, values);
  P p;
  assignFields(p, fields, values.data());
  return p;
}

template <typename P, std::size_t N>
void assignDefaults(P& p, const ParamField<P> (&fields)[N]) {
  double values[N];
  for (std::size_t i = 0; i < N; ++i) values[i] = fields[i].default_value;
  assignFields(p, fields, values);
}

template <typename P, std::size_t N>
std::vector<double> fieldValues(const P& p, const ParamField<P> (&fields)[N]) {
  std::vector<double> out;
  out.reserve(N);
  for (const ParamField<P>& f : fields) {
    out.push_back(f.whole != nullptr ? static_cast<double>(p.*f.whole) : p.*f.real);
  }
  return out;
}

}  // namespace appld

#pragma once
/// Number formatting for error and rejection messages, the one formatter of the tree.

#include <Eigen/Core>

#include <cstdio>
#include <string>

namespace swarmtwin {

/// A double with up to 10 significant digits ("0.3", "12.5", "nan", "inf").
inline std::string FormatNumber(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", x);
  return buffer;
}

/// "(a, b, ...)" with FormatNumber for each coefficient.
template <typename Derived>
std::string FormatVector(const Eigen::MatrixBase<Derived>& v) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += FormatNumber(static_cast<double>(v(i)));
  }
  return out + ")";
}

}  // namespace swarmtwin

// What the stability report's text and JSON (stability_report.cpp) share with its
// plots and tables (stability_plots.cpp).
#pragma once
#include <cstdio>
#include <string>

namespace glp::stability::detail {

/// One number in printf format f.
inline std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace glp::stability::detail

#include "report_text.hpp"

#include <cmath>
#include <cstdio>

namespace mbobs::runner::report_text {

std::string fmt(double x) {
  char buffer[32];
  if (!std::isfinite(x)) return "n/a";
  if (x != 0.0 && (std::abs(x) < 1e-3 || std::abs(x) >= 1e5)) std::snprintf(buffer, sizeof buffer, "%.3g", x);
  else if (std::abs(x) >= 100) std::snprintf(buffer, sizeof buffer, "%.0f", x);
  else std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

std::string md(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace mbobs::runner::report_text

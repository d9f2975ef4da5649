#pragma once
// Text of the Markdown reports (report.md of `run` and of `tune`). Private to the runner.
#include <string>

namespace mbobs::runner::report_text {

/// A figure with 3 significant digits ("n/a" if not finite; %g beyond 1e-3..1e5).
std::string fmt(double x);
/// Markdown table text: '|' escaped, line breaks as spaces.
std::string md(const std::string& text);

}  // namespace mbobs::runner::report_text

#pragma once
/// Progress of a study. On a terminal: one line redrawn in place with a bar, the runs done, the
/// rate and the time left. Otherwise (a pipe, CI): one line per finished run.
#include <chrono>
#include <cstdio>
#include <string>

#include "mbobs/runner/execution.hpp"

namespace mbobs::runner {

class Progress {
public:
  /// `terminal`: draw the bar (the caller checks isatty).
  Progress(std::FILE* out, bool terminal);
  /// Called once per finished run (serialized by runStudy).
  void update(const std::string& pass, std::size_t done, std::size_t total, const RunResult& run);
  /// Ends the bar's line, if one is drawn.
  void finish();

private:
  std::FILE* out_;
  bool terminal_;
  bool open_ = false;
  std::string pass_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace mbobs::runner

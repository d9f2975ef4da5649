#pragma once
// Shared by the runner tests: a temporary folder in which the mbobs program runs, small
// experiment files, and JSON helpers.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace runner_test {

namespace fs = std::filesystem;

struct Result {
  int exitCode = -1;
  bool signalled = false;
  std::string out, err;
};

std::string program();
std::string sourceDir();
std::string readFile(const fs::path& path);
nlohmann::json readJson(const fs::path& path);
bool contains(const std::string& text, const std::string& part);

/// A fresh temporary folder, removed at the end; `run` executes mbobs there.
struct Sandbox {
  fs::path work;
  fs::path capture;
  Sandbox();
  ~Sandbox();
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  /// `mbobs <arguments>` (a shell word list) in `work`; checks it did not die by a signal.
  Result run(const std::string& arguments) const;
  /// Writes `document` to work/name and returns name.
  std::string write(const std::string& name, const nlohmann::json& document) const;
  std::string writeText(const std::string& name, const std::string& text) const;
  std::vector<std::string> files(const fs::path& folder = {}) const;
};

/// `mbobs <arguments>` started in box.work without waiting (stdout to box.capture/progress,
/// stderr to box.capture/err); when box.capture/progress holds `text` (or after `seconds`), sends
/// `signal` and returns the exit status (waitpid).
int interruptWhen(const Sandbox& box, const std::vector<std::string>& arguments, const std::string& text,
                  int seconds, int signal);

/// A small four-bar study: `sets` of {gyro coupler, encoder crank}, filters errorEKF and DEKF,
/// 1 s at 5 ms, 2 repetitions, 2 timing repetitions, plots off.
nlohmann::json smallStudy();

/// results.json without the fields that depend on timing (cost of every run).
nlohmann::json withoutTiming(nlohmann::json results);

/// One line on stderr, starting "mbobs: error: ", containing every part.
void checkOneLineError(const Result& r, const std::vector<std::string>& parts);

}  // namespace runner_test

#include "support.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

namespace runner_test {

std::string program() {
  if (const char* build = std::getenv("MBOBS_BUILD_DIR")) {
    const fs::path candidate = fs::path(build) / "bin" / "mbobs";
    if (fs::exists(candidate)) return candidate.string();
  }
  return MBOBS_TEST_PROGRAM;
}

int interruptWhen(const Sandbox& box, const std::vector<std::string>& arguments, const std::string& text,
                  int seconds, int signal) {
  const std::string out = (box.capture / "progress").string();
  const std::string err = (box.capture / "err").string();
  const std::string path = program();
  std::vector<char*> argv{const_cast<char*>(path.c_str())};
  for (const auto& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (::chdir(box.work.c_str()) != 0) ::_exit(127);
    if (std::freopen(out.c_str(), "w", stdout) == nullptr || std::freopen(err.c_str(), "w", stderr) == nullptr)
      ::_exit(127);
    ::execv(path.c_str(), argv.data());
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (!contains(readFile(out), text) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, signal);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

std::string sourceDir() {
  if (const char* source = std::getenv("MBOBS_SOURCE_DIR")) return source;
  return MBOBS_TEST_SOURCE_DIR;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json readJson(const fs::path& path) {
  INFO("reading " << path);
  const std::string text = readFile(path);
  REQUIRE_FALSE(text.empty());
  return nlohmann::json::parse(text);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

namespace {
fs::path makeTemporaryFolder() {
  std::string pattern = (fs::temp_directory_path() / "mbobs-runner-test-XXXXXX").string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  REQUIRE(::mkdtemp(buffer.data()) != nullptr);
  return buffer.data();
}
}  // namespace

Sandbox::Sandbox() : work(makeTemporaryFolder()), capture(makeTemporaryFolder()) {}

Sandbox::~Sandbox() {
  std::error_code ec;
  fs::remove_all(work, ec);
  fs::remove_all(capture, ec);
}

Result Sandbox::run(const std::string& arguments) const {
  const std::string command = "cd '" + work.string() + "' && '" + program() + "' " + arguments + " >'" +
                              (capture / "out").string() + "' 2>'" + (capture / "err").string() + "' </dev/null";
  const int status = std::system(command.c_str());
  INFO("mbobs " << arguments);
  REQUIRE(status != -1);
  Result r;
  r.signalled = WIFSIGNALED(status);
  REQUIRE_FALSE(r.signalled);
  REQUIRE(WIFEXITED(status));
  r.exitCode = WEXITSTATUS(status);
  r.out = readFile(capture / "out");
  r.err = readFile(capture / "err");
  return r;
}

std::string Sandbox::write(const std::string& name, const nlohmann::json& document) const {
  return writeText(name, document.dump(2));
}

std::string Sandbox::writeText(const std::string& name, const std::string& text) const {
  std::ofstream(work / name, std::ios::binary) << text;
  return name;
}

std::vector<std::string> Sandbox::files(const fs::path& folder) const {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder.empty() ? work : work / folder))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

nlohmann::json smallStudy() {
  return nlohmann::json::parse(R"({
    "name": "small",
    "model": {"plugin": "fourbar"},
    "model_errors": {"kinds": ["gravity", "initial_position"], "scale": 1},
    "sensor_sets": [
      {"name": "gyro coupler", "sensors": [{"plugin": "gyroscope", "attach": "coupler"}]},
      {"name": "encoder crank", "sensors": [{"plugin": "encoder", "attach": "crank", "period_s": 0.01}]}
    ],
    "filters": [{"plugin": "errorEKF"}, {"plugin": "DEKF"}],
    "dt": 0.005,
    "duration": 1,
    "repetitions": 2,
    "seed": 7,
    "timing_repetitions": 2,
    "output": {"plots": false}
  })");
}

nlohmann::json withoutTiming(nlohmann::json results) {
  for (auto& run : results["runs"]) run.erase("cost");
  return results;
}

void checkOneLineError(const Result& r, const std::vector<std::string>& parts) {
  INFO("stderr: " << r.err);
  INFO("stdout: " << r.out);
  CHECK(r.exitCode == 2);
  std::vector<std::string> lines;
  std::istringstream in(r.err);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].rfind("mbobs: error: ", 0) == 0);
  for (const auto& part : parts) CHECK(contains(lines[0], part));
}

}  // namespace runner_test

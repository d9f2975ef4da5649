// What happens to the output of `mbobs run` when the world around it misbehaves: another run
// takes the folder, threads or memory run out, the disk is full, signals arrive. Nothing that
// was reported as kept is lost, nothing half-written is left, the program never aborts.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "../support/address_sanitizer.hpp"
#include "support.hpp"

using namespace runner_test;
using nlohmann::json;

namespace {

/// `mbobs run FILE --out OUT --jobs 1` started in the background, stdout and stderr captured.
struct Background {
  pid_t pid = -1;
  fs::path out, err;

  Background(const Sandbox& box, const std::vector<std::string>& arguments)
      : out(box.capture / "bg-out"), err(box.capture / "bg-err") {
    fs::remove(out);  // not the output of an earlier one
    fs::remove(err);
    pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      if (::chdir(box.work.c_str()) != 0) ::_exit(127);
      if (std::freopen(out.c_str(), "w", stdout) == nullptr || std::freopen(err.c_str(), "w", stderr) == nullptr)
        ::_exit(127);
      const std::string path = program();
      std::vector<char*> argv{const_cast<char*>(path.c_str())};
      for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(path.c_str(), argv.data());
      ::_exit(127);
    }
  }

  /// Waits until stdout holds `text` (at most 30 s).
  void waitFor(const std::string& text) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!contains(readFile(out), text) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    REQUIRE(contains(readFile(out), text));
  }

  /// The exit code; fails the test if the program died by a signal.
  int exitCode() const {
    int status = 0;
    ::waitpid(pid, &status, 0);
    INFO(readFile(err));
    REQUIRE(WIFEXITED(status));
    return WEXITSTATUS(status);
  }
};

/// 240 short runs, a few seconds in all.
json longStudy() {
  json study = smallStudy();
  study["repetitions"] = 60;
  study["timing_repetitions"] = 1;
  return study;
}

/// Files of `folder` whose name starts with `prefix`.
std::vector<std::string> startingWith(const fs::path& folder, const std::string& prefix) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename().string().rfind(prefix, 0) == 0) names.push_back(entry.path().filename().string());
  return names;
}

/// Runs `script` with `sh -c` in `box.work` inside a private mount namespace (unshare), so that
/// it may mount a small tmpfs; false if this system allows no such namespace.
bool inMountNamespace(const Sandbox& box, const std::string& script, int* code) {
  if (std::system("unshare -rm true >/dev/null 2>&1") != 0) return false;
  box.writeText("namespace.sh", script);
  const std::string command = "cd '" + box.work.string() + "' && unshare -rm sh namespace.sh '" + program() +
                              "' >'" + (box.capture / "ns-out").string() + "' 2>'" + (box.capture / "ns-err").string() +
                              "'";
  const int status = std::system(command.c_str());
  REQUIRE(WIFEXITED(status));
  *code = WEXITSTATUS(status);
  return true;
}

/// `mbobs <arguments>` in `box.work` with at most `kilobytes` of address space (ulimit -v);
/// nothing under AddressSanitizer, which needs far more address space than such a limit.
std::optional<Result> runLimited(const Sandbox& box, long kilobytes, const std::string& arguments) {
  if (MBOBS_ADDRESS_SANITIZER) {
    WARN("skipped under AddressSanitizer: it needs far more address space than the limit this test sets");
    return std::nullopt;
  }
  const std::string command = "cd '" + box.work.string() + "' && ulimit -v " + std::to_string(kilobytes) + " && '" +
                              program() + "' " + arguments + " >'" + (box.capture / "out").string() + "' 2>'" +
                              (box.capture / "err").string() + "'";
  const int status = std::system(command.c_str());
  REQUIRE(WIFEXITED(status));
  Result r;
  r.exitCode = WEXITSTATUS(status);
  r.out = readFile(box.capture / "out");
  r.err = readFile(box.capture / "err");
  return r;
}

}  // namespace

TEST_CASE("a study whose output folder appears while it runs is kept beside it, as the message says", "[runner]") {
  Sandbox box;
  box.write("long.json", longStudy());
  Background run(box, {"run", "long.json", "--out", "out", "--jobs", "1"});
  run.waitFor("[1/");
  fs::create_directory(box.work / "out");  // another run (or a user) takes the name
  CHECK(run.exitCode() == 2);
  const std::string err = readFile(run.err);
  INFO(err);
  std::string expected = (box.work / "out").string();  // (built in steps: GCC 12 warns falsely on "'" + string)
  expected += "' appeared while mbobs was running and was left untouched; the results are in '";
  expected += (box.work / "out.kept-").string();
  CHECK(contains(err, expected));
  const auto kept = startingWith(box.work, "out.kept-");
  REQUIRE(kept.size() == 1);
  CHECK(contains(err, kept.front()));
  CHECK(readJson(box.work / kept.front() / "results.json")["complete"] == true);
  CHECK(readJson(box.work / kept.front() / "results.json")["runs"].size() == 240);
  CHECK(fs::is_empty(box.work / "out"));
  CHECK(startingWith(box.work, ".out.tmp-").empty());
}

TEST_CASE("threads that cannot be created: the study runs on the threads it got", "[runner]") {
  Sandbox box;
  json study = smallStudy();
  study["duration"] = study["dt"];  // one step per run
  study["repetitions"] = 100;       // 400 runs
  study["timing_repetitions"] = 1;
  box.write("many.json", study);
  // Each thread reserves its stack (8 MiB by default) and a malloc arena: 64 of them do not fit
  // in 600 MB of address space, a few do.
  const auto r = runLimited(box, 600000, "run many.json --out out --jobs 64");
  if (!r) return;
  INFO(r->err);
  INFO(r->out);
  CHECK(r->exitCode == 0);
  CHECK(readJson(box.work / "out/results.json")["runs"].size() == 400);
  CHECK(box.files() == std::vector<std::string>{"many.json", "out"});
}

TEST_CASE("errors: no space left for the results: exit code 2 and nothing left behind", "[runner][errors]") {
  Sandbox box;
  box.write("small.json", smallStudy());
  fs::create_directory(box.work / "full");
  // A 4 KiB file system: the staging folder fits, results.json does not.
  int code = -1;
  if (!inMountNamespace(box,
                        "mount -t tmpfs -o size=4k tmpfs full || exit 99\n"
                        "\"$1\" run small.json --out full/out\n"
                        "code=$?\n"
                        "\"$1\" simulate fourbar --duration 2 --out full/x.csv\n"
                        "echo \"$code $?\" >&2\n"
                        "ls -A full >&2\n",
                        &code)) {
    WARN("skipped: no mount namespace (unshare -rm) on this system");
    return;
  }
  REQUIRE(code != 99);
  const std::string err = readFile(box.capture / "ns-err");
  INFO(err);
  const auto errLines = [&] {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < err.size()) {
      const auto end = std::min(err.find('\n', start), err.size());
      out.push_back(err.substr(start, end - start));
      start = end + 1;
    }
    return out;
  }();
  REQUIRE(errLines.size() == 3);  // the two errors and the exit codes; `ls -A` of the empty folder prints nothing
  CHECK(contains(errLines[0], "mbobs: error: writing '"));
  CHECK(contains(errLines[0], "full/out/results.json' failed: No space left on device"));
  CHECK(contains(errLines[1], "mbobs: error: writing 'full/x.csv' failed: No space left on device"));
  CHECK(errLines[2] == "2 2");
}

TEST_CASE("SIGTERM and SIGHUP stop a study as Ctrl-C does, a second signal leaves nothing", "[runner]") {
  Sandbox box;
  box.write("long.json", longStudy());
  for (const int signal : {SIGTERM, SIGHUP}) {
    INFO("signal " << signal);
    Background run(box, {"run", "long.json", "--out", "out", "--jobs", "1"});
    run.waitFor("[3/");
    ::kill(run.pid, signal);
    CHECK(run.exitCode() == 128 + signal);
    const json results = readJson(box.work / "out/results.json");
    CHECK(results["complete"] == false);
    CHECK(results["runs"].size() >= 3);
    CHECK(box.files() == std::vector<std::string>{"long.json", "out"});
    fs::remove_all(box.work / "out");
  }
  // Runs of a few hundred milliseconds, so that the second signal comes while the first waits
  // for the runs in progress.
  json slow = smallStudy();
  slow["duration"] = 60;
  slow["repetitions"] = 10;
  slow["timing_repetitions"] = 1;
  box.write("slow.json", slow);
  for (const int second : {SIGINT, SIGTERM}) {
    INFO("second signal " << second);
    Background run(box, {"run", "slow.json", "--out", "out", "--jobs", "2"});
    run.waitFor("[1/");
    ::kill(run.pid, SIGINT);
    if (second == SIGINT) {  // the same signal twice: the first must be taken before (they do not queue)
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (!contains(readFile(run.err), "finishing the runs in progress") && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ::kill(run.pid, second);
    CHECK(run.exitCode() == 128 + second);
    CHECK(box.files() == std::vector<std::string>{"long.json", "slow.json"});  // no out, no .out.tmp-*
  }
}

TEST_CASE("errors: a model too large for the memory there is names what could not be created", "[runner][errors]") {
  Sandbox box;
  json study = smallStudy();
  study["model"] = {{"plugin", "pendulum-chain"}, {"parameters", {{"links", 4096}}}};
  study["model_errors"] = {{"kinds", json::array()}};
  study["sensor_sets"] = json::parse(R"([{"name": "tip", "sensors": [{"plugin": "gyroscope", "attach": "link1"}]}])");
  study["filters"] = json::parse(R"([{"plugin": "DEKF"}])");
  box.write("chain.json", study);
  const auto r = runLimited(box, 1500000, "validate chain.json");
  if (!r) return;
  // 4096 links: the dense matrices of the model's own initial state (n = 3 · 4096 coordinates)
  // already need more than 1.5 GB; without a limit, DEKF's covariances would be next.
  checkOneLineError(*r, {"chain.json: /model: the initial state of the true model: out of memory while creating it "
                        "(the model is too large for the memory there is, or the memory limit too low)"});
}

// The CPU time a kinema command costs from exec to exit (issue 20, item 4):
// `kinema --help`, and `kinema info` of the default scene and of the Fox. Each
// iteration forks and execs the command line binary and takes the child's
// user + system time from wait4; the benchmark's time is that CPU time
// (manual time), not the wall clock of a shared machine.
//
// Baseline: KINEMA_BASELINE_CLI (another build's kinema, e.g. one from before
// the modules) adds the same rows for it, run after this build's.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

// The child's CPU seconds, or a negative number if it did not exit with 0.
double child_cpu_seconds(const std::string& binary, const std::vector<std::string>& arguments) {
  std::vector<char*> argv = {const_cast<char*>(binary.c_str())};
  for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t child = fork();
  if (child == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (child < 0 || wait4(child, &status, 0, &usage) != child || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void run(benchmark::State& state, const std::string& binary, const std::vector<std::string>& arguments) {
  if (!std::filesystem::exists(binary)) {
    state.SkipWithError(("no " + binary).c_str());
    return;
  }
  for (auto _ : state) {
    const double seconds = child_cpu_seconds(binary, arguments);
    if (seconds < 0) {
      state.SkipWithError("the command failed");
      return;
    }
    state.SetIterationTime(seconds);
  }
}

const std::string kBuilt = std::string(KINEMA_BINARY_DIR) + "/cli/kinema";
const std::string kScene = std::string(KINEMA_SOURCE_DIR) + "/assets/default/figure.json";
const std::string kFox = std::string(KINEMA_SHARED_ASSETS) + "/gltf/Fox/Fox.glb";

void register_rows(const std::string& label, const std::string& binary) {
  benchmark::RegisterBenchmark(("startup/help/" + label).c_str(), run, binary, std::vector<std::string>{"--help"})
      ->UseManualTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("startup/info_scene/" + label).c_str(), run, binary, std::vector<std::string>{"info", kScene})
      ->UseManualTime()->Unit(benchmark::kMillisecond);
  if (std::filesystem::exists(kFox))
    benchmark::RegisterBenchmark(("startup/info_fox/" + label).c_str(), run, binary, std::vector<std::string>{"info", kFox})
        ->UseManualTime()->Unit(benchmark::kMillisecond);
}

const bool registered = [] {
  register_rows("built", kBuilt);
  if (const char* baseline = std::getenv("KINEMA_BASELINE_CLI")) register_rows("baseline", baseline);
  return true;
}();

}  // namespace

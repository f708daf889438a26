// startup_bench: how long everyday Buffy processes take from exec to exit, and how many shared
// libraries each loads (prints a table; run it by hand, never a timed test):
//   buffy --help, buffy catrib, buffy disasm, giles, buffy shade (no textures): start-up bound;
//   buffy render of a 320x240 one-sphere scene to TIFF (tests/bench/startup/sphere.rib).
// Each command runs once to warm the file cache, then `runs` times; min and median of the wall time
// and of the CPU time (user + system of the child). On a loaded machine the CPU time and the
// minimum wall time are the figures to compare.
// The shared-library count is what the dynamic loader maps (LD_TRACE_LOADED_OBJECTS, as ldd).
//   startup_bench [runs] [OTHER_BUFFY]: with another buffy executable (e.g. one built from an
//   older commit), each buffy command also runs with it, alternating run by run, so both see the
//   same machine load; its rows are marked "(other)".
#include <fmt/core.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Runs argv in `dir` with stdout/stderr to /dev/null; returns the wall time in ms (< 0: failed)
// and the child's CPU time (user + system) in *cpu_ms.
double run_once(const std::vector<std::string>& argv, const std::string& dir, bool trace = false,
                std::string* out = nullptr, double* cpu_ms = nullptr) {
  int pipefd[2] = {-1, -1};
  if (out && pipe(pipefd) != 0) return -1;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    FILE* null = std::fopen("/dev/null", "w");
    if (out) {
      dup2(pipefd[1], 1);
      close(pipefd[0]);
    } else {
      dup2(fileno(null), 1);
    }
    dup2(fileno(null), 2);
    if (trace) setenv("LD_TRACE_LOADED_OBJECTS", "1", 1);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  if (out) {
    close(pipefd[1]);
    char buf[4096];
    ssize_t n;
    while ((n = read(pipefd[0], buf, sizeof buf)) > 0) out->append(buf, size_t(n));
    close(pipefd[0]);
  }
  int status = 0;
  struct rusage ru {};
  wait4(pid, &status, 0, &ru);
  if (cpu_ms)
    *cpu_ms = 1e3 * (double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                     1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? ms : -1;
}

int shared_libraries(const std::string& exe) {
  std::string text;
  run_once({exe}, ".", true, &text);
  return int(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  const std::string bin = BUFFY_BIN_DIR, buffy = bin + "/buffy", giles = bin + "/giles";
  const std::string shaders = BUFFY_SHADER_DIR, src = BUFFY_SOURCE_DIR;
  const fs::path work = fs::temp_directory_path() / ("buffy_startup_bench_" + std::to_string(getpid()));
  fs::create_directories(work);
  fs::copy_file(src + "/scenes/shaders/plastic.sl", work / "plastic.sl", fs::copy_options::overwrite_existing);
  fs::copy_file(std::string(BUFFY_BENCH_DIR) + "/sphere.rib", work / "sphere.rib",
                fs::copy_options::overwrite_existing);
  const std::string plastic_slc = shaders + "/plastic.slc";
  struct Case {
    std::string name;
    std::vector<std::string> argv;
  };
  const std::vector<Case> cases = {
      {"buffy --help", {buffy, "--help"}},
      {"buffy catrib sphere.rib", {buffy, "catrib", "sphere.rib"}},
      {"buffy disasm plastic.slc", {buffy, "disasm", plastic_slc}},
      {"giles plastic.sl", {giles, "plastic.sl", "-o", "plastic.slc"}},
      {"buffy shade plastic.slc", {buffy, "shade", plastic_slc, "--res", "32"}},
      {"buffy render sphere.rib (320x240 TIFF)", {buffy, "render", "sphere.rib"}},
  };
  const std::string other = argc > 2 ? argv[2] : "";
  fmt::print("shared libraries loaded: buffy {}, giles {}", shared_libraries(buffy), shared_libraries(giles));
  if (!other.empty()) fmt::print(", other buffy {} ({})", shared_libraries(other), other);
  fmt::print("\n");
  fmt::print("{:<42} {:>9} {:>9} {:>9} {:>9}   ({} runs; CPU = user + system)\n", "command",
             "wall min", "median", "CPU min", "median", runs);
  for (const Case& c : cases) {
    // The variants: this buffy, and the other one in its place when given.
    std::vector<std::vector<std::string>> variants = {c.argv};
    if (!other.empty() && c.argv[0] == buffy) {
      variants.push_back(c.argv);
      variants.back()[0] = other;
    }
    std::vector<std::vector<double>> t(variants.size()), cpu(variants.size());
    bool failed = false;
    for (const auto& v : variants) failed = failed || run_once(v, work.string()) < 0;
    if (failed) {
      fmt::print("{:<42} failed\n", c.name);
      continue;
    }
    for (int i = 0; i < runs; ++i)
      for (size_t k = 0; k < variants.size(); ++k) {
        double c_ms = 0;
        t[k].push_back(run_once(variants[k], work.string(), false, nullptr, &c_ms));
        cpu[k].push_back(c_ms);
      }
    for (size_t k = 0; k < variants.size(); ++k) {
      std::sort(t[k].begin(), t[k].end());
      std::sort(cpu[k].begin(), cpu[k].end());
      fmt::print("{:<42} {:>9.1f} {:>9.1f} {:>9.1f} {:>9.1f}\n", k == 0 ? c.name : "  (other)", t[k].front(),
                 t[k][t[k].size() / 2], cpu[k].front(), cpu[k][cpu[k].size() / 2]);
    }
  }
  std::error_code ec;
  fs::remove_all(work, ec);
  return 0;
}

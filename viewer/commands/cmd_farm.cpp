// buffy farm SCENE.rib --frames A-B [--tiles N] --slurm [--partition P] [--dry-run]
//            [--job-dir DIR] [--threads T] [--allow-programs]
// Hands a sequence (and each frame split into N tiles) to a Slurm cluster: writes one array job
// script whose task T renders frame A + T/N, tile T%N (`buffy render --frames F --tile I/N`),
// and, with tiles, a stitch job script that runs after every task succeeded (`buffy stitch`),
// then submits both with sbatch. Each task has its own log (DIR/logs/render-JOB-T.log) and exit
// code (Slurm's, and DIR/tasks/T.exit); DIR/resubmit.sh resubmits the tasks that failed or never
// finished, alone, and the stitch job after them. --dry-run prints the scripts and the sbatch
// commands instead. Scripts use absolute paths and run in the current folder, so the cluster's
// nodes must share it (docs/farm.md; OpenCue and HTCondor are described there too).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "command.h"

extern char** environ;

namespace buffy::cmd_farm {
namespace {

namespace fs = std::filesystem;

struct Args {
  std::string rib, frames, partition, job_dir;
  int tiles = 1;
  int threads = 1;
  bool slurm = false;
  bool dry_run = false;
  bool allow_programs = false;
};

std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

// Runs argv (searched in PATH), capturing its standard output; returns its exit status (-1: it
// could not be started).
int run_capture(const std::vector<std::string>& argv, std::string& out) {
  int pipefd[2];
  if (pipe(pipefd) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipefd[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipefd[0]);
  posix_spawn_file_actions_addclose(&actions, pipefd[1]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipefd[1]);
  if (spawned != 0) {
    close(pipefd[0]);
    return -1;
  }
  char buf[4096];
  ssize_t n;
  while ((n = read(pipefd[0], buf, sizeof buf)) > 0) out.append(buf, size_t(n));
  close(pipefd[0]);
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -2;  // -2: killed by a signal
}

struct Job {
  std::string name;  // the scene's stem
  fs::path dir, cwd, buffy, scene;
  int first = 0, last = 0, tiles = 1, tasks = 0, threads = 1;
  std::string partition;
  bool allow_programs = false;
};

std::string header(const Job& j, const std::string& job_name, const std::string& log) {
  std::ostringstream s;
  s << "#!/bin/bash\n";
  s << "#SBATCH --job-name=" << job_name << "\n";
  s << "#SBATCH --output=" << (j.dir / "logs" / log).string() << "\n";
  s << "#SBATCH --chdir=" << j.cwd.string() << "\n";
  s << "#SBATCH --cpus-per-task=" << j.threads << "\n";
  if (!j.partition.empty()) s << "#SBATCH --partition=" << j.partition << "\n";
  return s.str();
}

std::string task_file(const Job& j, const std::string& what) {
  return sh_quote((j.dir / "tasks").string() + "/") + "\"$task\"" + sh_quote(what);
}

std::string render_script(const Job& j) {
  std::ostringstream s;
  s << header(j, "buffy-" + j.name, "render-%A-%a.log");
  s << "#SBATCH --array=0-" << (j.tasks - 1) << "\n";
  s << "# buffy farm: " << j.scene.string() << " frames " << j.first << "-" << j.last;
  if (j.tiles > 1) s << ", " << j.tiles << " tiles each";
  s << ".\n# Task T renders frame " << j.first << " + T/" << j.tiles;
  if (j.tiles > 1) s << ", tile T%" << j.tiles;
  s << ". Its exit code is Slurm's and tasks/T.exit's; its log is logs/render-JOB-T.log.\n";
  s << "# Resubmit one task alone: sbatch --array=T " << (j.dir / "render.sh").string() << "\n";
  s << "# (or " << (j.dir / "resubmit.sh").string() << ": every failed task, then the stitch)\n";
  s << "set -u\n";
  s << "task=${SLURM_ARRAY_TASK_ID:?run this as a Slurm array task}\n";
  s << "frame=$((" << j.first << " + task / " << j.tiles << "))\n";
  if (j.tiles > 1) s << "tile=$((task % " << j.tiles << "))\n";
  s << "echo \"buffy farm: task $task: frame $frame";
  if (j.tiles > 1) s << " tile $tile/" << j.tiles;
  s << " on $(hostname)\"\n";
  s << "rm -f " << task_file(j, ".exit") << "\n";
  s << sh_quote(j.buffy.string()) << " render " << sh_quote(j.scene.string())
    << " --frames \"$frame\" --threads " << j.threads;
  if (j.allow_programs) s << " --allow-programs";
  if (j.tiles > 1)
    s << " --tile \"$tile/" << j.tiles << "\" --tile-list " << task_file(j, ".tiles");
  s << "\nrc=$?\n";
  s << "echo \"$rc\" > " << task_file(j, ".exit") << "\n";
  s << "echo \"buffy farm: task $task exit code $rc\"\n";
  s << "exit \"$rc\"\n";
  return s.str();
}

std::string stitch_script(const Job& j) {
  std::ostringstream s;
  s << header(j, "buffy-" + j.name + "-stitch", "stitch-%j.log");
  s << "# buffy farm: stitches the tiles every render task listed (tasks/T.tiles) into the\n"
    << "# frames' images. Submitted to run after the render array succeeded.\n";
  s << "set -u\n";
  s << "lists=()\n";
  s << "for task in $(seq 0 " << (j.tasks - 1) << "); do lists+=(--list " << task_file(j, ".tiles")
    << "); done\n";
  s << sh_quote(j.buffy.string()) << " stitch \"${lists[@]}\"\n";
  s << "rc=$?\n";
  s << "echo \"$rc\" > " << sh_quote((j.dir / "stitch.exit").string()) << "\n";
  s << "exit \"$rc\"\n";
  return s.str();
}

std::string resubmit_script(const Job& j) {
  std::ostringstream s;
  s << "#!/bin/bash\n";
  s << "# buffy farm: resubmits, as one array job, the render tasks whose tasks/T.exit is missing\n"
    << "# or not 0 (run it once the first submission has finished)";
  if (j.tiles > 1) s << ", then the stitch job after them";
  s << ".\nset -eu\n";
  s << "failed=()\n";
  s << "for task in $(seq 0 " << (j.tasks - 1) << "); do\n";
  s << "  [ \"$(cat " << task_file(j, ".exit") << " 2>/dev/null)\" = 0 ] || failed+=(\"$task\")\n";
  s << "done\n";
  s << "dependency=()\n";
  s << "if [ ${#failed[@]} -eq 0 ]; then\n  echo \"every render task succeeded\"\nelse\n";
  s << "  ids=$(IFS=,; echo \"${failed[*]}\")\n";
  s << "  job=$(sbatch --parsable --array=\"$ids\" " << sh_quote((j.dir / "render.sh").string())
    << ")\n";
  s << "  echo \"resubmitted tasks $ids as job ${job%%;*}\"\n";
  s << "  dependency=(--dependency=afterok:\"${job%%;*}\" --kill-on-invalid-dep=yes)\n";
  s << "fi\n";
  if (j.tiles > 1) {
    s << "stitch=$(sbatch --parsable \"${dependency[@]}\" "
      << sh_quote((j.dir / "stitch.sh").string()) << ")\n";
    s << "echo \"stitch job ${stitch%%;*}\"\n";
  }
  return s.str();
}

bool write_file(const fs::path& p, const std::string& text, bool executable) {
  std::ofstream out(p);
  out << text;
  out.close();
  if (!out) return false;
  if (executable) {
    std::error_code ec;
    fs::permissions(p, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add, ec);
  }
  return true;
}

// sbatch --parsable prints "JOBID" or "JOBID;CLUSTER".
bool submit(const std::vector<std::string>& argv, std::string& job_id) {
  std::string out;
  const int rc = run_capture(argv, out);
  if (rc == -1) {
    std::fprintf(stderr, "buffy farm: cannot run %s (is Slurm's client installed and on PATH?)\n",
                 argv[0].c_str());
    return false;
  }
  if (rc != 0) {
    std::fprintf(stderr, "buffy farm: %s failed (exit code %d)%s%s\n", argv[0].c_str(), rc,
                 out.empty() ? "" : ": ", out.c_str());
    return false;
  }
  job_id = out.substr(0, out.find_first_of(";\n"));
  if (job_id.empty() || job_id.find_first_not_of("0123456789") != std::string::npos) {
    std::fprintf(stderr, "buffy farm: sbatch printed no job id (\"%s\")\n", out.c_str());
    return false;
  }
  return true;
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + sh_quote(a);
  return s;
}

int run_farm(const Args& args) {
  if (!args.slurm) {
    std::fprintf(stderr,
                 "buffy farm: choose a scheduler: --slurm (for OpenCue and HTCondor see "
                 "docs/farm.md)\n");
    return 1;
  }
  Job j;
  {
    const size_t dash = args.frames.find('-');
    try {
      size_t used = 0;
      j.first = std::stoi(args.frames, &used);
      if (dash == std::string::npos) {
        j.last = j.first;
        if (used != args.frames.size()) throw std::invalid_argument("frames");
      } else {
        if (used != dash) throw std::invalid_argument("frames");
        const std::string b = args.frames.substr(dash + 1);
        j.last = std::stoi(b, &used);
        if (used != b.size()) throw std::invalid_argument("frames");
      }
    } catch (...) {
      std::fprintf(stderr, "buffy farm: bad --frames \"%s\" (expected A-B)\n", args.frames.c_str());
      return 1;
    }
    if (j.first > j.last) {
      std::fprintf(stderr, "buffy farm: bad --frames \"%s\": A must not be after B\n",
                   args.frames.c_str());
      return 1;
    }
  }
  std::error_code ec;
  j.tiles = args.tiles;
  j.threads = args.threads;
  j.tasks = (j.last - j.first + 1) * j.tiles;
  j.partition = args.partition;
  j.allow_programs = args.allow_programs;
  j.cwd = fs::current_path();
  j.scene = fs::absolute(args.rib).lexically_normal();
  j.name = j.scene.stem().string();
  j.buffy = fs::read_symlink("/proc/self/exe", ec);
  j.dir = fs::absolute(args.job_dir.empty() ? j.name + ".farm" : args.job_dir).lexically_normal();

  const std::string render = render_script(j);
  const std::string stitch = j.tiles > 1 ? stitch_script(j) : std::string();
  const std::string resubmit = resubmit_script(j);
  std::vector<std::string> render_cmd = {"sbatch", "--parsable", (j.dir / "render.sh").string()};
  std::vector<std::string> stitch_cmd = {"sbatch", "--parsable", "--dependency=afterok:JOBID",
                                         "--kill-on-invalid-dep=yes",
                                         (j.dir / "stitch.sh").string()};
  if (args.dry_run) {
    std::printf("# %s\n%s\n", (j.dir / "render.sh").string().c_str(), render.c_str());
    if (!stitch.empty())
      std::printf("# %s\n%s\n", (j.dir / "stitch.sh").string().c_str(), stitch.c_str());
    std::printf("# submitted with:\n%s\n", command_line(render_cmd).c_str());
    if (!stitch.empty()) std::printf("%s\n", command_line(stitch_cmd).c_str());
    return 0;
  }
  fs::create_directories(j.dir / "logs", ec);
  fs::create_directories(j.dir / "tasks", ec);
  if (ec) {
    std::fprintf(stderr, "buffy farm: cannot make %s: %s\n", j.dir.string().c_str(),
                 ec.message().c_str());
    return 1;
  }
  if (!write_file(j.dir / "render.sh", render, true) ||
      (!stitch.empty() && !write_file(j.dir / "stitch.sh", stitch, true)) ||
      !write_file(j.dir / "resubmit.sh", resubmit, true)) {
    std::fprintf(stderr, "buffy farm: cannot write the job scripts in %s\n",
                 j.dir.string().c_str());
    return 1;
  }
  std::string render_id, stitch_id;
  if (!submit(render_cmd, render_id)) return 1;
  std::printf("buffy farm: render job %s: %d tasks (frames %d-%d", render_id.c_str(), j.tasks,
              j.first, j.last);
  if (j.tiles > 1) std::printf(" x %d tiles", j.tiles);
  std::printf("), logs in %s\n", (j.dir / "logs").string().c_str());
  if (!stitch.empty()) {
    stitch_cmd[2] = "--dependency=afterok:" + render_id;
    if (!submit(stitch_cmd, stitch_id)) return 1;
    std::printf("buffy farm: stitch job %s runs after job %s succeeded\n", stitch_id.c_str(),
                render_id.c_str());
  }
  std::printf(
      "buffy farm: a failed task T resubmits alone with: sbatch --array=T %s\n"
      "            (every failed one, then the stitch: %s)\n",
      (j.dir / "render.sh").string().c_str(), (j.dir / "resubmit.sh").string().c_str());
  std::fflush(stdout);
  return 0;
}

buffy::CommandRegistration reg{
    "farm", "render a sequence (and tiles of each frame) on a Slurm cluster", [](CLI::App& sub) {
      auto args = std::make_shared<Args>();
      sub.add_option("scene", args->rib, "the RIB file")->required()->check(CLI::ExistingFile);
      sub.add_option("--frames", args->frames, "frames A-B (or one frame N)")->required();
      sub.add_option("--tiles", args->tiles, "tiles per frame (stitched by a dependent job)")
          ->check(CLI::Range(1, 4096));
      sub.add_flag("--slurm", args->slurm, "submit to Slurm (sbatch)");
      sub.add_option("--partition", args->partition, "the Slurm partition");
      sub.add_flag("--dry-run", args->dry_run, "print the job scripts instead of submitting");
      sub.add_option("--job-dir", args->job_dir,
                     "where scripts, logs and exit codes go (NAME.farm)");
      sub.add_option("--threads", args->threads, "threads (and Slurm CPUs) per task")
          ->check(CLI::Range(1, 1024));
      sub.add_flag("--allow-programs", args->allow_programs,
                   "pass --allow-programs to buffy render (Procedural \"RunProgram\")");
      return std::function<int()>([args] { return run_farm(*args); });
    }};

}  // namespace
}  // namespace buffy::cmd_farm

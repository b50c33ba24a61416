// `phong batch`: a shard of a job list rendered into a dataset folder (docs/batch.md). The work is
// phong::batch (include/phong/batch.h); this file chooses the shard (the command line, else Slurm's or
// Kubernetes' environment), checks the list, and shows progress.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "cli.h"

#include "phong/batch.h"
#include "phong/error.h"

namespace phong::cli {
namespace {

std::optional<int> environmentInt(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  if (*end != '\0' || n < 0 || n > 1'000'000'000)
    throw Error(ErrorCode::Usage, "", name, std::string("'") + v + "' is not a whole number");
  return static_cast<int>(n);
}

std::string duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  return text;
}

class BatchCommand : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* cmd = app.add_subcommand("batch", "Render a dataset: a job list's meshes x views, one shard of it");
    cmd->add_option("jobs", jobs_, "The job file (JSON Lines, docs/batch.md)")->required();
    cmd->add_option("-o,--output", output_, "The dataset folder (OUT/<id>/<view>.png, OUT/manifest/)");
    cmd->add_flag("--check", check_, "Only check the job file and print what it holds");
    cmd->add_option("--shard", shard_, "I/N: render shard I (from 0) of N (default: Slurm's or Kubernetes' index, else 0/1)");
    cmd->add_option("--shards", shards_, "N shards, this one given by JOB_COMPLETION_INDEX (a Kubernetes Indexed Job)");
    cmd->add_flag("--resume", resume_, "Skip the views whose files match the manifests' SHA-256, redo the rest");
    cmd->add_option("--progress", progress_, "auto (a bar on a terminal), bar, json (a line a second on stderr), none")
        ->check(CLI::IsMember({"auto", "bar", "json", "none"}))
        ->capture_default_str();
    cmd->add_option("--aov-format", arrays_, "standard (PFM, 16-bit PNG ids) or npy")
        ->check(CLI::IsMember({"standard", "npy"}))
        ->capture_default_str();
    cmd->add_option("--threads", threads_, "Cores to use (default: all)");
    cmd->add_option("--workers", workers_, "Views rendered at once, each on threads/workers cores (default: one per core)");
    cmd->footer(
        "The shard: --shard I/N; else SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT (a Slurm job array 0..N-1);\n"
        "else JOB_COMPLETION_INDEX of --shards N; else the whole list. N shards write\n"
        "exactly the files of one run. Exit status: 0 every view written, 1 a job failed (see the manifest), 2 usage.\n"
        "Examples:\n"
        "  phong batch jobs.jsonl --check\n"
        "  phong batch jobs.jsonl -o out\n"
        "  phong batch jobs.jsonl -o out --shard 3/16 --resume\n"
        "  sbatch --array=0-15 deploy/slurm/render-array.sbatch jobs.jsonl out");
    cmd_ = cmd;
    return cmd;
  }

  int run() override {
    const batch::JobList list = batch::readJobs(jobs_);
    if (check_) {
      std::printf("%s: %zu jobs, %zu views\n", jobs_.c_str(), list.jobs.size(), list.viewCount());
      return 0;
    }
    if (output_.empty()) throw Error(ErrorCode::Usage, "", "-o", "the dataset folder is required (or --check)");
    batch::RunOptions options;
    options.outputDir = output_;
    options.shard = chooseShard();
    options.resume = resume_;
    options.arrays = arrays_ == "npy" ? batch::ArrayFormat::Npy : batch::ArrayFormat::Standard;
    options.threads = threads_;
    options.workers = workers_;
    const bool terminal = ::isatty(STDERR_FILENO);
    const std::string mode = progress_ == "auto" ? (terminal ? "bar" : "none") : progress_;
    if (mode == "bar") options.progress = [this](const batch::Progress& p) { bar(p); };
    if (mode == "json") options.progress = [this](const batch::Progress& p) { jsonLine(p); };

    const batch::Summary s = batch::run(list, options);
    if (mode == "bar") std::fputc('\n', stderr);
    std::fprintf(stderr, "phong batch: shard %s: %zu views: %zu rendered, %zu already done, %zu failed, %.1f s\n",
                 options.shard.name().c_str(), s.views, s.rendered, s.skipped, s.failed, s.seconds);
    for (const std::string& f : s.failures) std::fprintf(stderr, "phong batch: failed: %s\n", f.c_str());
    return s.failed > 0 ? 1 : 0;
  }

 private:
  batch::Shard chooseShard() const {
    if (!shard_.empty()) {
      if (shards_ > 0) throw Error(ErrorCode::Usage, "", "--shards", "give --shard I/N or --shards N, not both");
      return batch::parseShard(shard_);
    }
    if (shards_ > 0) {
      const std::optional<int> index = environmentInt("JOB_COMPLETION_INDEX");
      if (!index) throw Error(ErrorCode::Usage, "", "--shards", "JOB_COMPLETION_INDEX is not set (a Kubernetes Indexed Job sets it)");
      return batch::parseShard(std::to_string(*index) + "/" + std::to_string(shards_));
    }
    if (const std::optional<int> task = environmentInt("SLURM_ARRAY_TASK_ID")) {
      // SLURM_ARRAY_TASK_COUNT counts the tasks submitted, not the shards: an array resubmitted for two
      // failed tasks (--array=3,7) has a count of 2. Only an array 0..N−1 says which shard of how many.
      const std::optional<int> count = environmentInt("SLURM_ARRAY_TASK_COUNT");
      const std::optional<int> first = environmentInt("SLURM_ARRAY_TASK_MIN"), last = environmentInt("SLURM_ARRAY_TASK_MAX");
      if (!count || !first || !last || *first != 0 || *last != *count - 1)
        throw Error(ErrorCode::Usage, "", "SLURM_ARRAY_TASK_ID",
                    "this job array is not 0-" + std::string(count ? std::to_string(*count - 1) : "N") +
                        " (tasks " + (first ? std::to_string(*first) : "?") + "-" + (last ? std::to_string(*last) : "?") +
                        "): give the shard as --shard $SLURM_ARRAY_TASK_ID/N");
      return batch::parseShard(std::to_string(*task) + "/" + std::to_string(*count));
    }
    return {};
  }

  // views done/total, views/s, ETA, the job: one line redrawn in place.
  void bar(const batch::Progress& p) const {
    const double rate = p.seconds > 0 ? static_cast<double>(p.rendered) / p.seconds : 0;
    const double eta = rate > 0 ? static_cast<double>(p.total - p.done) / rate : NAN;
    const int width = 30, filled = p.total ? static_cast<int>(width * p.done / p.total) : width;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu views  %.1f views/s  ETA %s  %s%s\x1b[K", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), p.done, p.total, rate, duration(eta).c_str(), p.job.c_str(),
                 p.failed ? (" (" + std::to_string(p.failed) + " failed)").c_str() : "");
    std::fflush(stderr);
  }

  // One JSON line a second at most (and the last one).
  void jsonLine(const batch::Progress& p) {
    if (p.done < p.total && p.seconds - lastJson_ < 1.0) return;
    lastJson_ = p.seconds;
    const double rate = p.seconds > 0 ? static_cast<double>(p.rendered) / p.seconds : 0;
    std::string job;
    for (const char c : p.job) job += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
    std::fprintf(stderr,
                 "{\"done\":%zu,\"total\":%zu,\"rendered\":%zu,\"skipped\":%zu,\"failed\":%zu,\"seconds\":%.3f,"
                 "\"views_per_s\":%.3f,\"job\":\"%s\"}\n",
                 p.done, p.total, p.rendered, p.skipped, p.failed, p.seconds, rate, job.c_str());
    std::fflush(stderr);
  }

  CLI::App* cmd_ = nullptr;
  std::string jobs_, output_, shard_, progress_ = "auto", arrays_ = "standard";
  int shards_ = 0;
  bool check_ = false, resume_ = false;
  int threads_ = 0, workers_ = 0;
  double lastJson_ = -1.0;
};

}  // namespace

std::unique_ptr<Command> makeBatchCommand() { return std::make_unique<BatchCommand>(); }

}  // namespace phong::cli

// `uavsim sweep FILE --out DIR`: every point of a sweep file (policies x seeds x grid) into a run
// folder of DIR/runs/, gathered into DIR/results.csv (docs/sweeps.md).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "cli.h"
#include "commands.h"
#include "uavsim/pipeline/compare.h"
#include "uavsim/sweep/sweep.h"

namespace uavsim::app {
namespace {

struct SweepArgs {
  std::string file;
  std::string out;
  int jobs = 0;
  bool quiet = false;
  bool no_report = false;
  bool force = false;
};

void Sweep(const SweepArgs& a) {
  sweep::SweepSpec spec;
  try {
    spec = sweep::LoadSweepFile(a.file);
  } catch (const sweep::SweepError& e) {
    throw UsageError(e.what());
  }
  sweep::SweepOptions options;
  options.out_dir = a.out.empty() ? std::filesystem::path("runs") / ("sweep-" + spec.name)
                                  : std::filesystem::path(a.out);
  options.jobs = a.jobs;
  const std::size_t points = sweep::Points(spec).size();
  const bool primary = sweep::LauncherRank() == 0;  // under MPI, rank 0 alone claims and speaks
  const bool speaks = !a.quiet && primary;
  if (primary) ClaimOutput(options.out_dir, "sweep", "--out " + options.out_dir.string(), a.force, Restart::kResume, a.quiet);
  if (speaks) {
    std::fprintf(stderr,
                 "sweep %s: %zu runs (%zu policies x %zu seeds x %zu grid points) into %s\n",
                 spec.name.c_str(), points, spec.policies.size(), spec.seeds.size(),
                 points / (spec.policies.size() * spec.seeds.size()), options.out_dir.c_str());
  }
  std::optional<SweepProgressLine> line(std::in_place, speaks);
  const sweep::SweepResult result =
      sweep::RunSweep(spec, options, [&](const sweep::SweepProgress& p) { line->Update(p); });
  line.reset();
  if (!result.primary) return;  // an MPI rank's: rank 0 reports
  int failed = 0;
  for (const sweep::PointResult& r : result.results)
    failed += r.status == sweep::PointResult::Status::kFailed;
  const bool reported = !a.no_report && failed < static_cast<int>(result.points.size());
  if (reported) pipeline::WriteSweepReport(options.out_dir);
  FinishOutput(options.out_dir);
  if (!a.quiet) {
    std::printf("sweep %s: %zu runs, %d failed, %.1f s; %s%s\n", spec.name.c_str(),
                result.points.size(), failed, result.wall_s,
                (options.out_dir / "results.csv").c_str(),
                reported ? (", " + (options.out_dir / "report.html").string()).c_str() : "");
    for (std::size_t k = 0; k < result.points.size(); ++k) {
      if (result.results[k].status == sweep::PointResult::Status::kFailed) {
        std::printf("  failed %s: %s\n", result.points[k].id.c_str(),
                    result.results[k].error.c_str());
      }
    }
  }
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep",
                                     "Fly every point of a sweep file (policies x seeds x a grid "
                                     "of scenario keys) into DIR/runs/, "
                                     "gathered into DIR/results.csv (docs/sweeps.md)");
  cmd->add_option("file", args->file, "Sweep file (TOML, [sweep]: docs/sweeps.md)")->required();
  cmd->add_option("--out", args->out,
                  "Sweep folder (default: runs/sweep-<name>); a sweep started again there "
                  "skips the runs it finished");
  cmd->add_option("--jobs", args->jobs, "Runs at once (default: the machine's cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--quiet", args->quiet, "Print nothing but errors");
  cmd->add_flag("--force", args->force,
                "Empty the sweep folder first: start afresh instead of skipping the runs it "
                "finished (docs/faults.md)");
  cmd->add_flag(
      "--no-report", args->no_report,
      "Skip report.html and statistics.csv (each figure's mean and 95 % interval over the seeds)");
  cmd->callback([args] { Sweep(*args); });
}

}  // namespace uavsim::app

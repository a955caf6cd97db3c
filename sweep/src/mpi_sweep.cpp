#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "runner.h"
#include "uavsim/sweep/sweep.h"

namespace uavsim::sweep {
namespace {

constexpr int kTag = 16;
constexpr int kStop = -1;

/// What a rank sends rank 0: the point it flew (kStop before its first), and how it ended.
struct Message {
  int point = kStop;
  int status = 0;
  double wall_s = 0.0;
  char error[2048] = {};
};

Message MessageOf(int point, const PointResult& r) {
  Message m;
  m.point = point;
  m.status = static_cast<int>(r.status);
  m.wall_s = r.wall_s;
  std::strncpy(m.error, r.error.c_str(), sizeof m.error - 1);
  return m;
}

/// Rank 0: flies points itself, one at a time, and hands the others out as the ranks ask.
void Hand(Runner& runner, int ranks) {
  std::size_t next = 0;
  int asking = ranks - 1;  // ranks not yet told to stop
  // The next point that must fly, checked here, or kStop.
  const auto take = [&]() -> int {
    while (next < runner.size()) {
      const std::size_t k = next++;
      if (runner.Prepare(k)) return static_cast<int>(k);
    }
    return kStop;
  };
  while (asking > 0 || runner.running() > 0 || next < runner.size()) {
    bool moved = false;
    if (runner.running() == 0 && next < runner.size()) {
      if (const int k = take(); k != kStop) runner.Launch(static_cast<std::size_t>(k));
      moved = true;
    }
    if (runner.Reap(false) >= 0) moved = true;
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTag, MPI_COMM_WORLD, &waiting, &status);
    if (waiting) {
      Message m;
      MPI_Recv(&m, sizeof m, MPI_BYTE, status.MPI_SOURCE, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (m.point != kStop) {
        runner.Record(static_cast<std::size_t>(m.point),
                      {static_cast<PointResult::Status>(m.status), m.error, m.wall_s});
        runner.AddRemote(-1);
      }
      int k = take();
      MPI_Send(&k, 1, MPI_INT, status.MPI_SOURCE, kTag, MPI_COMM_WORLD);
      if (k == kStop)
        --asking;
      else
        runner.AddRemote(+1);
      moved = true;
    }
    if (moved)
      runner.Report(next);
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  runner.Report(next);
}

/// A rank other than 0: asks for a point, flies it, answers with its result, until told to stop.
void Work(Runner& runner) {
  Message m;
  for (;;) {
    MPI_Send(&m, sizeof m, MPI_BYTE, 0, kTag, MPI_COMM_WORLD);
    int k = kStop;
    MPI_Recv(&k, 1, MPI_INT, 0, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k == kStop) return;
    m = MessageOf(k, runner.Fly(static_cast<std::size_t>(k)));
  }
}

}  // namespace

// What Open MPI's mpirun, PMIx (Slurm's srun --mpi=pmix) and PMI launchers tell their ranks.
constexpr const char* kRankVariables[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"};

bool UnderMpi() {
  return std::any_of(std::begin(kRankVariables), std::end(kRankVariables),
                     [](const char* variable) { return std::getenv(variable) != nullptr; });
}

int LauncherRank() {
  for (const char* variable : kRankVariables) {
    if (const char* rank = std::getenv(variable)) return std::atoi(rank);
  }
  return 0;
}

SweepResult RunSweepUnderMpi(const SweepSpec& spec, const SweepOptions& options,
                             const std::function<void(const SweepProgress&)>& progress) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const std::function<void(const SweepProgress&)> quiet;
  SweepOptions one_at_a_time = options;
  one_at_a_time.jobs = 1;
  Runner runner(spec, one_at_a_time, rank == 0 ? progress : quiet);
  if (rank == 0) runner.Begin();
  MPI_Barrier(MPI_COMM_WORLD);  // the folders are there before any rank writes into them
  SweepResult result;
  if (rank == 0) {
    Hand(runner, ranks);
    result = runner.Finish();
  } else {
    Work(runner);
    result.primary = false;
  }
  MPI_Finalize();
  return result;
}

}  // namespace uavsim::sweep

// Helper program of sweeps_mpi_test, run under mpirun: the fake sweep (fake_study.h) through the
// MPI backend into DIR. KILL_RANK >= 0 makes that rank SIGKILL itself after KILL_AFTER
// evaluations, as a node failure would.
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "core/common/error.h"
#include "sweeps/mpi_backend.h"
#include "tests/sweeps/fake_study.h"

int main(int argc, char** argv) {
  using namespace aerosens::sweeps;
  if (argc != 6) {
    std::cerr << "usage: sweeps_mpi_child DIR THREADS KILL_RANK KILL_AFTER RANK_TIMEOUT_S\n";
    return 2;
  }
  mpi::Session session(&argc, &argv);
  const StudyPlan plan = fake::FakePlan(8);
  fake::FakeCounters counters;
  EngineOptions options;
  options.threads = std::atoi(argv[2]);
  const int kill_rank = std::atoi(argv[3]);
  const int kill_after = session.rank() == kill_rank ? std::atoi(argv[4]) : 0;
  mpi::MpiOptions mpi_options;
  mpi_options.rank_timeout_s = std::atof(argv[5]);
  mpi_options.heartbeat_s = 0.2;
  try {
    const SweepSummary s =
        mpi::RunSweepMpi(session, plan, fake::FakeFunctions(plan, &counters, kill_after, 3000),
                         fake::FakeProvenance(), options, mpi_options, argv[1]);
    if (session.rank() == 0)
      std::printf("runs %llu\n", static_cast<unsigned long long>(s.runs_executed));
  } catch (const mpi::PeerFailed& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "rank " << session.rank() << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

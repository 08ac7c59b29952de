// The MPI backend of the sweep engine (built with AEROSENS_MPI; docs/cluster.md):
// `mpirun -n N aerosens sweep STUDY.yaml -o DIR`.
//
// Every rank builds the same plan (checked by its identity hash at the start). Rank 0 owns DIR
// through the engine's SweepSession (the same checks, recovery, results.csv and study.json as a
// single process) and hands out work units, truth-flight groups (sweeps/shard.h) so that common
// random numbers hold, largest first, on request: dynamic load balancing, since runs differ in cost.
// Each rank, rank 0 included, evaluates its units with oneTBB on its own cores and sends back the
// finished rows, which rank 0 appends; at the end results.csv is sorted by run_id, so the
// directory equals a single-process run except `wall_ms`, and study.json `mpi` records what each
// rank produced.
//
// Failures: a rank that stays silent for `rank_timeout_s` (it died, under `mpirun
// --enable-recovery`, which keeps the others running) is treated as lost and its unfinished
// groups go to the other ranks. Without --enable-recovery Open MPI aborts the whole job when a
// rank dies: it sends SIGTERM to the others, on which rank 0 syncs results.csv and writes
// study.json with status "interrupted" and the missing runs before it exits; `--resume` (with or
// without MPI) completes the study.
//
// Only the thread that created the Session makes MPI calls (MPI_THREAD_FUNNELED); messages are
// polled with MPI_Iprobe and a short sleep, so a waiting rank does not spin a core.
#pragma once

#include <filesystem>
#include <stdexcept>

#include "sweeps/engine.h"

namespace aerosens::sweeps::mpi {

// MPI for the lifetime of the object: MPI_Init_thread and MPI_Finalize. Blocks SIGTERM and SIGINT
// before MPI starts its threads (rank 0 handles them in RunSweepMpi; the other ranks unblock them).
//
// After a peer was lost (RunSweepMpi calls MarkPeerLost) the destructor does not call
// MPI_Finalize: in Open MPI 4.1 it is a fence over every process of the job, which can wait
// forever for the dead one even under `mpirun --enable-recovery`. The survivors then simply exit;
// mpirun --enable-recovery still returns their exit code. Every file is complete by then.
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  void MarkPeerLost() { peer_lost_ = true; }
  bool peer_lost() const { return peer_lost_; }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool peer_lost_ = false;
};

// Collective: the largest `code` of all ranks (0 when every rank passed 0), so that all ranks stop
// together when one failed before the sweep.
int AgreeOnCode(int code);
// Collective: rank 0's `value` on every rank.
int BroadcastFromRoot(int value);

struct MpiOptions {
  double rank_timeout_s = 60.0;  // s, silence after which a peer is treated as lost
  double heartbeat_s = 1.0;      // s, between "alive" messages of a busy or waiting rank
  double poll_s = 0.001;         // s, sleep between polls when no message is waiting
};

// Thrown on the other ranks when rank 0 failed before or during the sweep (rank 0 reports the
// error itself); `code` is the exit code to return.
class PeerFailed : public std::runtime_error {
 public:
  PeerFailed(const std::string& what, int code) : std::runtime_error(what), code(code) {}
  int code;
};

// Collective over MPI_COMM_WORLD. Returns on rank 0 the summary of the study (as RunSweep), on
// the other ranks their own counts. InputError / JobError on rank 0 as RunSweep; PeerFailed on the
// others when rank 0 failed. Marks `session` when a rank was lost (rank 0 tells the others).
SweepSummary RunSweepMpi(Session& session, const StudyPlan& plan, const RunFunctions& functions,
                         const StudyProvenance& provenance, const EngineOptions& options,
                         const MpiOptions& mpi_options, const std::filesystem::path& dir);

}  // namespace aerosens::sweeps::mpi

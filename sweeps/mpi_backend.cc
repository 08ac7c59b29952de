#include "sweeps/mpi_backend.h"

#include <mpi.h>
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "core/common/error.h"
#include "core/common/host_name.h"

namespace aerosens::sweeps::mpi {
namespace {

using Clock = std::chrono::steady_clock;

enum Tag : int {
  kTagReport = 1,  // worker -> 0: finished rows, finished groups, capacity for more
  kTagAssign = 2,  // 0 -> worker: work groups
  kTagStop = 3,    // 0 -> worker: every run is recorded (or the sweep failed); finish. Carries
                   // 1 when a rank was lost (no MPI_Finalize then), else 0
  kTagFinal = 4,   // worker -> 0: the worker's counts, its last message
  kTagAlive = 5,   // 0 -> a waiting worker: rank 0 is alive
};

constexpr int kHelloBytes = 160;  // identity hash, host, threads

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void Sleep(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// Byte-buffer serialisation of the messages.
class Writer {
 public:
  void U64(std::uint64_t v) { buf_.append(reinterpret_cast<const char*>(&v), sizeof(v)); }
  void Str(const std::string& s) {
    U64(s.size());
    buf_ += s;
  }
  std::string Take() { return std::move(buf_); }

 private:
  std::string buf_;
};

class Reader {
 public:
  explicit Reader(const std::string& buf) : buf_(buf) {}
  std::uint64_t U64() {
    if (pos_ + sizeof(std::uint64_t) > buf_.size()) throw JobError("MPI: truncated message");
    std::uint64_t v;
    std::memcpy(&v, buf_.data() + pos_, sizeof(v));
    pos_ += sizeof(v);
    return v;
  }
  std::string Str() {
    const std::uint64_t n = U64();
    if (pos_ + n > buf_.size()) throw JobError("MPI: truncated message");
    std::string s = buf_.substr(pos_, n);
    pos_ += n;
    return s;
  }

 private:
  const std::string& buf_;
  std::size_t pos_ = 0;
};

void PutGroup(const WorkGroup& g, Writer* w) {
  w->U64(g.index);
  w->U64(g.truth);
  w->U64(static_cast<std::uint64_t>(g.replication));
  w->U64(g.runs.size());
  for (std::uint64_t id : g.runs) w->U64(id);
}

WorkGroup GetGroup(Reader* r) {
  WorkGroup g;
  g.index = r->U64();
  g.truth = static_cast<std::size_t>(r->U64());
  g.replication = static_cast<int>(r->U64());
  const std::uint64_t n = r->U64();
  for (std::uint64_t i = 0; i < n; ++i) g.runs.push_back(r->U64());
  return g;
}

// Non-blocking sends whose buffers live until MPI is done with them.
class Outbox {
 public:
  void Send(std::string buf, int dest, int tag) {
    auto p = std::make_unique<Pending>();
    p->buf = std::move(buf);
    p->dest = dest;
    p->t0 = Clock::now();
    MPI_Isend(p->buf.data(), static_cast<int>(p->buf.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD,
              &p->request);
    pending_.push_back(std::move(p));
  }
  // Completes what can be completed; returns the age in seconds of the oldest unfinished send to
  // `dest` (0 when none).
  void Poll() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&(*it)->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : it + 1;
    }
  }
  double OldestTo(int dest) const {
    double age = 0;
    for (const auto& p : pending_) {
      if (p->dest == dest) age = std::max(age, Since(p->t0));
    }
    return age;
  }
  bool Empty() const { return pending_.empty(); }
  // Gives up on the sends to a lost rank (MPI frees them if they ever complete). The buffers are
  // kept until the Outbox is destroyed.
  void Abandon(int dest) {
    for (auto& p : pending_) {
      if (p->dest == dest && p->request != MPI_REQUEST_NULL) {
        MPI_Request_free(&p->request);
        abandoned_.push_back(std::move(p));
      }
    }
    pending_.erase(std::remove(pending_.begin(), pending_.end(), nullptr), pending_.end());
  }

 private:
  struct Pending {
    MPI_Request request = MPI_REQUEST_NULL;
    std::string buf;
    int dest = 0;
    Clock::time_point t0;
  };
  std::vector<std::unique_ptr<Pending>> pending_, abandoned_;
};

// A message received with MPI_Iprobe + MPI_Recv.
struct Message {
  int source = 0, tag = 0;
  std::string data;
};

bool TryReceive(int source, Message* m) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return false;
  int bytes = 0;
  MPI_Get_count(&status, MPI_BYTE, &bytes);
  m->data.resize(static_cast<std::size_t>(bytes));
  m->source = status.MPI_SOURCE;
  m->tag = status.MPI_TAG;
  MPI_Recv(m->data.data(), bytes, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return true;
}

std::string PlanHash(const StudyPlan& plan) {
  std::string text = std::to_string(plan.num_runs()) + "\n";
  for (const auto& [k, v] : plan.identity) text += k + "=" + v + "\n";
  return HashHex(text);
}

// A queue of work groups shared by the threads of one rank.
struct GroupQueue {
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<WorkGroup> groups;
  bool closed = false;
  int running = 0;
  // Blocks until a group is available (true) or the queue is closed (false).
  bool Pop(WorkGroup* g) {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return closed || !groups.empty(); });
    if (closed) return false;
    *g = std::move(groups.front());
    groups.pop_front();
    ++running;
    return true;
  }
  void Done() {
    std::lock_guard<std::mutex> lock(mutex);
    --running;
  }
  void Close() {
    std::lock_guard<std::mutex> lock(mutex);
    closed = true;
    cv.notify_all();
  }
};

// ------------------------------------------------------------------------------------------------
// Rank 0.

struct WorkerState {
  bool alive = true;   // not lost and not finished
  bool final = false;  // sent its counts
  bool lost = false;
  std::uint64_t want = 0;  // groups requested and not yet assigned
  Clock::time_point last_seen, last_alive_sent;
  std::map<std::uint64_t, WorkGroup> outstanding;  // assigned, not reported done
};

// The stop message: whether a rank was lost.
std::string StopMessage(bool peer_lost) {
  Writer w;
  w.U64(peer_lost ? 1 : 0);
  return w.Take();
}

// Rank 0's side of the sweep: its own threads run groups from the queue while the loop of Run()
// handles the other ranks' messages one at a time (reports, final counts), gives a lost rank's
// unfinished groups back to the queue, hands out groups on request, and stops every rank when the
// study is complete.
class Coordinator {
 public:
  Coordinator(Session& session, const StudyPlan& plan, const RunFunctions& functions,
              const EngineOptions& options, const MpiOptions& mpi_options, SweepSession& sweep,
              std::vector<RankRecord> ranks)
      : session_(session),
        mpi_options_(mpi_options),
        sweep_(sweep),
        ranks_(std::move(ranks)),
        runner_(plan, functions, options.common_random_numbers),
        workers_(static_cast<std::size_t>(session.size())) {
    std::vector<WorkGroup> pending = sweep.pending();
    std::stable_sort(pending.begin(), pending.end(), [](const WorkGroup& a, const WorkGroup& b) {
      return a.runs.size() > b.runs.size();  // largest first: the tail stays short
    });
    for (auto& g : pending) queue_.groups.push_back(std::move(g));
    for (auto& w : workers_) w.last_seen = w.last_alive_sent = Clock::now();
    if (!workers_.empty()) workers_[0].alive = false;  // rank 0 itself
  }

  SweepSummary Run() {
    std::thread local([this] { RunLocalGroups(); });
    for (;;) {
      bool busy = ReceiveMessages();
      outbox_.Poll();
      if (LocalFailure()) break;
      RequeueLostRanks();
      busy |= ServeRequests();
      if (!stop_sent_ && sweep_.runs_remaining() == 0) StopEveryRank();
      if (stop_sent_ && !AnyWorkerAlive()) break;
      if (!busy) Sleep(mpi_options_.poll_s);
    }
    if (!stop_sent_) StopAfterLocalFailure();
    local.join();
    return Finish();
  }

 private:
  // A finished run's rows, counted for the rank that ran it when the sweep keeps them.
  void Accept(RunRows&& rows, int rank) {
    if (sweep_.Accept(std::move(rows))) {
      std::lock_guard<std::mutex> lock(ranks_mutex_);
      ++ranks_[static_cast<std::size_t>(rank)].runs;
    }
  }

  // Rank 0's own threads; an exception stops the sweep (LocalFailure) and is rethrown by Finish.
  void RunLocalGroups() {
    try {
      RunPulledGroups(
          sweep_.threads(), [&](WorkGroup* g) { return queue_.Pop(g); },
          [&](const WorkGroup& g) {
            try {
              runner_.Run(
                  g, [&](RunRows&& rows) { Accept(std::move(rows), 0); }, cancelled_);
            } catch (...) {
              queue_.Done();
              throw;
            }
            queue_.Done();
          });
    } catch (...) {
      std::lock_guard<std::mutex> lock(fatal_mutex_);
      fatal_ = std::current_exception();
      cancelled_ = true;
    }
  }

  bool LocalFailure() {
    std::lock_guard<std::mutex> lock(fatal_mutex_);
    return fatal_ != nullptr;
  }

  // Every message waiting; true if there was one.
  bool ReceiveMessages() {
    bool any = false;
    while (TryReceive(MPI_ANY_SOURCE, &message_)) {
      any = true;
      WorkerState& w = workers_[static_cast<std::size_t>(message_.source)];
      w.last_seen = Clock::now();
      Reader r(message_.data);
      if (message_.tag == kTagReport) HandleReport(message_.source, &r, &w);
      if (message_.tag == kTagFinal) HandleFinal(message_.source, &r, &w);
    }
    return any;
  }

  // A worker's finished runs, the groups it completed and how many more it can take.
  void HandleReport(int source, Reader* r, WorkerState* w) {
    const std::uint64_t n_rows = r->U64();
    for (std::uint64_t i = 0; i < n_rows; ++i) {
      RunRows rows;
      rows.run_id = r->U64();
      rows.failed = r->U64() != 0;
      rows.text = r->Str();
      Accept(std::move(rows), source);
    }
    const std::uint64_t n_done = r->U64();
    for (std::uint64_t i = 0; i < n_done; ++i) w->outstanding.erase(r->U64());
    const std::uint64_t capacity = r->U64();
    if (w->alive) w->want += capacity;
  }

  // A worker's last message: its counts; it has stopped.
  void HandleFinal(int source, Reader* r, WorkerState* w) {
    std::lock_guard<std::mutex> lock(ranks_mutex_);
    RankRecord& rec = ranks_[static_cast<std::size_t>(source)];
    rec.groups = r->U64();
    rec.simulations = r->U64();
    worker_sims_ += rec.simulations;
    worker_sim_s_ += static_cast<double>(r->U64()) * 1e-6;
    worker_eval_s_ += static_cast<double>(r->U64()) * 1e-6;
    w->final = true;
    w->alive = false;
  }

  // A rank silent (or not reading) for longer than the timeout is lost: its unfinished runs go back
  // to the front of the queue.
  void RequeueLostRanks() {
    for (int rank = 1; rank < session_.size(); ++rank) {
      WorkerState& w = workers_[static_cast<std::size_t>(rank)];
      if (!w.alive) continue;
      const double silent = Since(w.last_seen);
      if (silent <= mpi_options_.rank_timeout_s &&
          outbox_.OldestTo(rank) <= mpi_options_.rank_timeout_s)
        continue;
      w.alive = false;
      w.lost = true;
      session_.MarkPeerLost();
      outbox_.Abandon(rank);
      std::uint64_t requeued = 0;
      {
        std::lock_guard<std::mutex> lock(queue_.mutex);
        for (auto& [index, g] : w.outstanding) {
          WorkGroup todo = g;
          todo.runs.clear();
          for (std::uint64_t id : g.runs) {
            if (!sweep_.IsDone(id)) todo.runs.push_back(id);
          }
          requeued += todo.runs.size();
          if (!todo.runs.empty()) queue_.groups.push_front(std::move(todo));
        }
        queue_.cv.notify_all();
      }
      w.outstanding.clear();
      std::lock_guard<std::mutex> lock(ranks_mutex_);
      ranks_[static_cast<std::size_t>(rank)].lost = true;
      std::fprintf(stderr,
                   "sweep: MPI rank %d (%s) silent for %.0f s: treated as lost; its %llu "
                   "unfinished runs go to the other ranks\n",
                   rank, ranks_[static_cast<std::size_t>(rank)].host.c_str(), silent,
                   static_cast<unsigned long long>(requeued));
      sweep_.SetRanks(ranks_);
    }
  }

  // Groups for every rank that asked, largest first; a heartbeat to a waiting rank when there is
  // nothing to give. True if a group was sent.
  bool ServeRequests() {
    bool sent = false;
    for (int rank = 1; rank < session_.size() && !stop_sent_; ++rank) {
      WorkerState& w = workers_[static_cast<std::size_t>(rank)];
      if (!w.alive || w.want == 0) continue;
      std::vector<WorkGroup> give;
      {
        std::lock_guard<std::mutex> lock(queue_.mutex);
        while (w.want > 0 && !queue_.groups.empty()) {
          give.push_back(std::move(queue_.groups.front()));
          queue_.groups.pop_front();
          --w.want;
        }
      }
      if (give.empty()) {
        if (Since(w.last_alive_sent) >= mpi_options_.heartbeat_s) {
          outbox_.Send("", rank, kTagAlive);
          w.last_alive_sent = Clock::now();
        }
        continue;
      }
      Writer msg;
      msg.U64(give.size());
      for (const WorkGroup& g : give) PutGroup(g, &msg);
      outbox_.Send(msg.Take(), rank, kTagAssign);
      w.last_alive_sent = Clock::now();
      for (auto& g : give) w.outstanding.emplace(g.index, std::move(g));
      sent = true;
    }
    return sent;
  }

  // The study is complete: every rank that has not sent its counts is told to stop.
  void StopEveryRank() {
    for (int rank = 1; rank < session_.size(); ++rank) {
      const WorkerState& w = workers_[static_cast<std::size_t>(rank)];
      if (w.final) continue;
      outbox_.Send(StopMessage(session_.peer_lost()), rank, kTagStop);
      if (w.lost) outbox_.Abandon(rank);  // it may still be alive, but nothing waits for it
    }
    stop_sent_ = true;
    cancelled_ = true;
    queue_.Close();
  }

  // A local failure: the live ranks are told to stop.
  void StopAfterLocalFailure() {
    for (int rank = 1; rank < session_.size(); ++rank) {
      if (workers_[static_cast<std::size_t>(rank)].alive)
        outbox_.Send(StopMessage(session_.peer_lost()), rank, kTagStop);
    }
    queue_.Close();
  }

  bool AnyWorkerAlive() const {
    for (int rank = 1; rank < session_.size(); ++rank)
      if (workers_[static_cast<std::size_t>(rank)].alive) return true;
    return false;
  }

  // Rank 0's counts recorded, the stop messages let out, then the sweep finished (or the local
  // failure rethrown after marking the study interrupted).
  SweepSummary Finish() {
    const GroupRunner::Stats own = runner_.stats();
    {
      std::lock_guard<std::mutex> lock(ranks_mutex_);
      ranks_[0].groups = own.groups;
      ranks_[0].simulations = own.simulations;
      sweep_.SetRanks(ranks_);
    }
    const auto t_drain = Clock::now();
    while (!outbox_.Empty() && Since(t_drain) < mpi_options_.rank_timeout_s) {
      outbox_.Poll();
      Sleep(mpi_options_.poll_s);
    }
    if (fatal_) {
      try {
        std::rethrow_exception(fatal_);
      } catch (const std::exception& e) {
        sweep_.MarkInterrupted(e.what());
      }
      std::rethrow_exception(fatal_);
    }
    GroupRunner::Stats total = own;
    total.simulations += worker_sims_;
    total.simulate_thread_s += worker_sim_s_;
    total.evaluate_thread_s += worker_eval_s_;
    return sweep_.Finish(total);
  }

  Session& session_;
  const MpiOptions& mpi_options_;
  SweepSession& sweep_;
  std::vector<RankRecord> ranks_;
  std::mutex ranks_mutex_;
  GroupRunner runner_;
  GroupQueue queue_;
  std::atomic<bool> cancelled_{false};
  std::exception_ptr fatal_;
  std::mutex fatal_mutex_;
  std::vector<WorkerState> workers_;
  Outbox outbox_;
  bool stop_sent_ = false;
  std::uint64_t worker_sims_ = 0;
  double worker_sim_s_ = 0, worker_eval_s_ = 0;
  Message message_;
};

// ------------------------------------------------------------------------------------------------
// The other ranks.

SweepSummary Work(Session& session, const StudyPlan& plan, const RunFunctions& functions,
                  const EngineOptions& options, const MpiOptions& mpi_options) {
  const int threads = ResolveThreads(options.threads);
  GroupRunner runner(plan, functions, options.common_random_numbers);
  GroupQueue queue;
  std::mutex out_mutex;
  std::vector<RunRows> out_rows;
  std::vector<std::uint64_t> out_groups;
  std::atomic<bool> cancelled{false};
  std::atomic<bool> compute_failed{false};
  std::thread compute([&] {
    try {
      RunPulledGroups(
          threads, [&](WorkGroup* g) { return queue.Pop(g); },
          [&](const WorkGroup& g) {
            runner.Run(
                g,
                [&](RunRows&& rows) {
                  std::lock_guard<std::mutex> lock(out_mutex);
                  out_rows.push_back(std::move(rows));
                },
                cancelled);
            std::lock_guard<std::mutex> lock(out_mutex);
            out_groups.push_back(g.index);
            queue.Done();
          });
    } catch (...) {
      compute_failed = true;
    }
  });

  Outbox outbox;
  std::uint64_t requested = 0;
  auto last_sent = Clock::now() - std::chrono::hours(1);
  auto last_heard = Clock::now();
  bool stop = false;
  std::string error;
  Message m;
  while (!stop) {
    bool busy = false;
    while (!stop && TryReceive(0, &m)) {
      busy = true;
      last_heard = Clock::now();
      if (m.tag == kTagAssign) {
        Reader r(m.data);
        const std::uint64_t n = r.U64();
        std::lock_guard<std::mutex> lock(queue.mutex);
        for (std::uint64_t i = 0; i < n; ++i) queue.groups.push_back(GetGroup(&r));
        requested -= std::min(requested, n);
        queue.cv.notify_all();
      } else if (m.tag == kTagStop) {
        Reader r(m.data);
        if (r.U64() != 0) session.MarkPeerLost();
        stop = true;
      }
    }
    if (stop) break;
    outbox.Poll();
    Writer msg;
    std::uint64_t capacity = 0;
    std::vector<RunRows> rows;
    std::vector<std::uint64_t> groups;
    {
      std::lock_guard<std::mutex> lock(out_mutex);
      rows.swap(out_rows);
      groups.swap(out_groups);
    }
    {
      std::lock_guard<std::mutex> lock(queue.mutex);
      const std::uint64_t busy_units =
          queue.groups.size() + static_cast<std::uint64_t>(queue.running);
      const std::uint64_t slots = static_cast<std::uint64_t>(threads);
      if (busy_units + requested < slots) capacity = slots - busy_units - requested;
    }
    if (!rows.empty() || !groups.empty() || capacity > 0 ||
        Since(last_sent) >= mpi_options.heartbeat_s) {
      msg.U64(rows.size());
      for (const RunRows& r : rows) {
        msg.U64(r.run_id);
        msg.U64(r.failed ? 1 : 0);
        msg.Str(r.text);
      }
      msg.U64(groups.size());
      for (std::uint64_t g : groups) msg.U64(g);
      msg.U64(capacity);
      requested += capacity;
      outbox.Send(msg.Take(), 0, kTagReport);
      last_sent = Clock::now();
      busy = true;
    }
    if (compute_failed) {
      error = "MPI rank " + std::to_string(session.rank()) + ": evaluation failed";
      break;
    }
    if (outbox.OldestTo(0) > mpi_options.rank_timeout_s ||
        (requested > 0 && Since(last_heard) > mpi_options.rank_timeout_s)) {
      session.MarkPeerLost();
      error = "MPI rank " + std::to_string(session.rank()) + ": rank 0 silent for " +
              std::to_string(static_cast<int>(mpi_options.rank_timeout_s)) + " s; giving up";
      break;
    }
    if (!busy) Sleep(mpi_options.poll_s);
  }
  cancelled = true;
  queue.Close();
  compute.join();
  if (!error.empty()) throw JobError(error);
  // Rows finished after the stop are duplicates of recorded runs (rank 0 has every run): dropped.
  const GroupRunner::Stats s = runner.stats();
  Writer fin;
  fin.U64(s.groups);
  fin.U64(s.simulations);
  fin.U64(static_cast<std::uint64_t>(s.simulate_thread_s * 1e6));
  fin.U64(static_cast<std::uint64_t>(s.evaluate_thread_s * 1e6));
  outbox.Send(fin.Take(), 0, kTagFinal);
  const auto t0 = Clock::now();
  while (!outbox.Empty()) {
    if (Since(t0) > mpi_options.rank_timeout_s) {
      session.MarkPeerLost();
      throw JobError("MPI rank " + std::to_string(session.rank()) + ": rank 0 silent; giving up");
    }
    outbox.Poll();
    Sleep(mpi_options.poll_s);
  }
  SweepSummary summary;
  summary.runs_executed = s.runs;
  summary.simulations = s.simulations;
  summary.simulate_thread_s = s.simulate_thread_s;
  summary.evaluate_thread_s = s.evaluate_thread_s;
  summary.threads = threads;
  return summary;
}

// Rank 0's handler of SIGTERM / SIGINT (Open MPI's abort of the job, scancel, Ctrl-C): records
// which runs are missing in study.json, then exits.
class SignalWatcher {
 public:
  explicit SignalWatcher(SweepSession* sweep) : sweep_(sweep), thread_([this] { Watch(); }) {}
  ~SignalWatcher() {
    stop_ = true;
    thread_.join();
  }

 private:
  void Watch() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGINT);
    const timespec wait{0, 200 * 1000 * 1000};
    while (!stop_) {
      const int sig = sigtimedwait(&set, nullptr, &wait);
      if (sig <= 0) continue;
      const char* name = sig == SIGTERM ? "SIGTERM" : "SIGINT";
      const std::vector<std::uint64_t> missing = sweep_->MissingRuns();
      sweep_->MarkInterrupted(std::string("rank 0 received ") + name +
                              ": the MPI job was aborted (a rank died, or the job was cancelled)");
      std::fprintf(stderr,
                   "aerosens: sweep interrupted by %s: %zu runs missing (run_id %s); the recorded "
                   "rows are kept: rerun the same command with --resume to complete the study\n",
                   name, missing.size(), FormatRunRanges(missing).c_str());
      std::fflush(stderr);
      std::_Exit(128 + sig);
    }
  }
  SweepSession* sweep_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

Session::Session(int* argc, char*** argv) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw JobError("MPI_Init_thread failed");
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (rank_ != 0) pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
}

Session::~Session() {
  if (!peer_lost_) MPI_Finalize();
}

int AgreeOnCode(int code) {
  int all = code;
  MPI_Allreduce(&code, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return all;
}

int BroadcastFromRoot(int value) {
  MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

SweepSummary RunSweepMpi(Session& session, const StudyPlan& plan, const RunFunctions& functions,
                         const StudyProvenance& provenance, const EngineOptions& options,
                         const MpiOptions& mpi_options, const std::filesystem::path& dir) {
  const int size = session.size();
  // Every rank must have built the same plan.
  char hello[kHelloBytes] = {};
  std::snprintf(hello, sizeof(hello), "%s|%d|%s", PlanHash(plan).c_str(),
                ResolveThreads(options.threads), HostName().c_str());
  std::vector<char> all(session.rank() == 0 ? static_cast<std::size_t>(size) * kHelloBytes : 1);
  MPI_Gather(hello, kHelloBytes, MPI_CHAR, all.data(), kHelloBytes, MPI_CHAR, 0, MPI_COMM_WORLD);

  if (session.rank() != 0) {
    int code = 0;
    MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (code != 0) throw PeerFailed("rank 0 refused the sweep", code);
    return Work(session, plan, functions, options, mpi_options);
  }

  std::vector<RankRecord> ranks(static_cast<std::size_t>(size));
  int code = 0;
  std::exception_ptr error;
  try {
    const std::string own = PlanHash(plan);
    for (int r = 0; r < size; ++r) {
      const std::string rec(all.data() + static_cast<std::size_t>(r) * kHelloBytes);
      const std::size_t a = rec.find('|'), b = rec.find('|', a + 1);
      RankRecord& rr = ranks[static_cast<std::size_t>(r)];
      rr.rank = r;
      rr.threads = std::atoi(rec.substr(a + 1, b - a - 1).c_str());
      rr.host = rec.substr(b + 1);
      if (rec.substr(0, a) != own) {
        throw InputError("MPI rank " + std::to_string(r) + " (" + rr.host +
                         ") built a different study (plan hash " + rec.substr(0, a) +
                         ", rank 0 has " + own +
                         "): every rank must read the same spec and config files");
      }
    }
  } catch (const InputError&) {
    code = kExitBadInput;
    error = std::current_exception();
  }
  std::unique_ptr<SweepSession> sweep;
  if (!error) {
    try {
      sweep = std::make_unique<SweepSession>(plan, provenance, options, dir);
      sweep->SetRanks(ranks);
    } catch (...) {
      error = std::current_exception();
      code = ExitCodeOf(error);
    }
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (error) std::rethrow_exception(error);
  SignalWatcher watcher(sweep.get());
  return Coordinator(session, plan, functions, options, mpi_options, *sweep, std::move(ranks))
      .Run();
}

}  // namespace aerosens::sweeps::mpi

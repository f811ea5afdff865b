#include "worker/process/worker_process.h"

#include <algorithm>
#include <csignal>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <sys/eventfd.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/log_escape.h"
#include "common/protocol.h"
#include "common/result_json.h"
#include "net/curve_keys.h"
#include "net/wire.h"
#include "worker/io/xyz.h"
#include "worker/engine/simd_path.h"
#include "worker/process/job_thread.h"
#include "worker/run/microstructure.h"

namespace rheo {

namespace P = protocol;
namespace fs = std::filesystem;
using steady = std::chrono::steady_clock;

namespace {

std::string default_worker_id() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  std::random_device rd;
  std::ostringstream os;
  os << host << "-" << getpid() << "-" << std::hex << (rd() & 0xffff);
  return os.str();
}

std::string host_name() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return host;
}

bool same(const msg::JobRef& a, const msg::JobRef& b) { return a.job_id == b.job_id && a.attempt == b.attempt; }

// A message that must be acknowledged: resent until ack or nack.
struct Pending {
  msg::Envelope envelope;
  msg::JobRef ref;
  std::string of;  // command, as the ack names it
  bool sent = false;
  steady::time_point sent_at;
  std::string spool_path;  // set for a spooled result
};

class Session {
 public:
  Session(const WorkerOptions& o, const std::atomic<bool>& stop, JobExecutor exec)
      : opt_(o), stop_(stop), exec_(std::move(exec)), ctx_(1), wake_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
    worker_id_ = opt_.worker_id.empty() ? default_worker_id() : opt_.worker_id;
    if (!opt_.server_key_file.empty()) {
      server_key_ = curve::read_key_file(opt_.server_key_file);
      secret_key_ = curve::read_key_file(opt_.key_file);
      public_key_ = curve::public_from_secret(secret_key_);
    }
    load_spool();
  }

  ~Session() {
    job_.reset();  // joins before the eventfd goes
    if (wake_fd_ >= 0) ::close(wake_fd_);
  }

  int run() {
    connect();
    idle_since_ = steady::now();
    last_turn_ = steady::now();
    for (;;) {
      poll_socket();
      pump_job();
      pump_outbox();
      beat();
      // Right before the silence is judged: a stop lands in the poll far
      // more often than anywhere else, and noticed only at the next turn it
      // would count as the scheduler's silence (and end the worker).
      notice_suspension();
      check_liveness();
      if (auto code = maybe_exit()) return *code;
      ask_for_work();
    }
  }

 private:
  // ---- connection ----
  void connect() {
    sock_ = std::make_unique<zmq::socket_t>(ctx_, zmq::socket_type::dealer);
    sock_->set(zmq::sockopt::linger, 0);
    sock_->set(zmq::sockopt::maxmsgsize, P::kMaxFrameBytes);
    if (!server_key_.empty()) {
      sock_->set(zmq::sockopt::curve_serverkey, server_key_);
      sock_->set(zmq::sockopt::curve_publickey, public_key_);
      sock_->set(zmq::sockopt::curve_secretkey, secret_key_);
    }
    sock_->connect(opt_.endpoint);
    if (!ever_connected_) last_heard_any_ = steady::now();
    ever_connected_ = true;
    last_heard_ = steady::now();
    next_beat_ = last_heard_;
    waiting_ = false;
    wire::send(*sock_, hello());
    // Whatever was in flight on the old connection goes again.
    for (auto& p : outbox_) p.sent = false;
    // ZeroMQ connects in the background: nothing is known until the
    // scheduler answers (poll_socket logs that).
    answered_ = false;
    spdlog::info("worker {}: connecting to {} (waiting for the scheduler to answer)", worker_id_, opt_.endpoint);
  }

  // `cores`: the engine threads this worker's jobs may use (--threads).
  msg::Envelope hello() const {
    return msg::encode(msg::Hello{worker_id_, P::kVersion, opt_.threads, host_name()});
  }

  // The loop turns every 20 ms at most (poll_socket). A much longer gap means
  // this process was stopped (SIGSTOP, Ctrl-Z, a suspended machine): the
  // scheduler's silence in that time was ours, so its clocks start again.
  void notice_suspension() {
    const auto now = steady::now();
    if (now - last_turn_ > kSuspendedAfter) {
      spdlog::warn("worker {}: this process did not run for {:.0f} s (stopped or suspended); waiting for the "
                   "scheduler afresh",
                   worker_id_, std::chrono::duration<double>(now - last_turn_).count());
      last_heard_ = last_heard_any_ = now;
    }
    last_turn_ = now;
  }

  // The parent (`rheosweep run`) is alive and held back: stopped (Ctrl-Z,
  // SIGSTOP: state T or t) or waiting for a core (a thread in state R: a
  // niced sweep on a loaded machine can wait tens of seconds for one). Its
  // broker's silence is then no reason to exit; only a parent whose threads
  // all sleep and still send nothing is silent. Every thread is looked at,
  // since the broker runs on its own (/proc/PID/task/TID/stat, field 3).
  bool parent_held_back() const {
    if (opt_.parent_pid <= 0) return false;
    std::error_code ec;
    const std::filesystem::path tasks = "/proc/" + std::to_string(opt_.parent_pid) + "/task";
    for (const auto& t : std::filesystem::directory_iterator(tasks, ec)) {
      std::ifstream stat(t.path() / "stat");
      std::string line;
      if (!std::getline(stat, line)) continue;
      const auto close = line.rfind(')');
      if (close == std::string::npos || close + 2 >= line.size()) continue;
      const char state = line[close + 2];
      if (state == 'R' || state == 'T' || state == 't') return true;
    }
    return false;
  }

  void check_liveness() {
    const auto now = steady::now();
    // While the parent is held back its scheduler's silence does not count
    // (looked at once a second).
    if (opt_.silence_exit_s && now - last_parent_look_ >= std::chrono::seconds(1)) {
      last_parent_look_ = now;
      if (parent_held_back()) last_heard_any_ = now;
    }
    if (opt_.silence_exit_s && !fatal_ &&
        now - last_heard_any_ > std::chrono::milliseconds(static_cast<long>(*opt_.silence_exit_s * 1000))) {
      spdlog::error("worker {}: scheduler silent for {} s; exiting", worker_id_, *opt_.silence_exit_s);
      fatal_ = 1;
      return;
    }
    if (!sock_) {
      if (now >= reconnect_at_) connect();
      return;
    }
    if (now - last_heard_ <= P::kHeartbeatInterval * P::kLiveness) return;
    spdlog::warn("worker {}: scheduler silent for {} heartbeats; reconnecting in {} ms", worker_id_, P::kLiveness,
                 backoff_.count());
    sock_.reset();
    reconnect_at_ = now + backoff_;
    backoff_ = std::min(backoff_ * 2, P::kReconnectMax);
  }

  void poll_socket() {
    // The job thread's eventfd wakes the poll when it posts a checkpoint or
    // ends; the timeout bounds how late a signal or deadline is noticed.
    zmq::pollitem_t items[2] = {{nullptr, wake_fd_, ZMQ_POLLIN, 0}, {sock_ ? sock_->handle() : nullptr, 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, sock_ ? 2 : 1, std::chrono::milliseconds(20));
    } catch (const zmq::error_t&) {
      return;  // EINTR: the signal flag is looked at below
    }
    if (items[0].revents & ZMQ_POLLIN) {
      std::uint64_t count;
      [[maybe_unused]] const auto n = ::read(wake_fd_, &count, sizeof count);
    }
    if (!sock_ || !(items[1].revents & ZMQ_POLLIN)) return;
    while (auto got = wire::receive(*sock_, /*router=*/false)) {
      if (auto* bad = std::get_if<wire::Malformed>(&*got)) {
        spdlog::warn("worker {}: dropped message from scheduler: {}", worker_id_, bad->reason);
        continue;
      }
      last_heard_ = last_heard_any_ = steady::now();
      backoff_ = P::kReconnectInitial;
      if (!answered_) spdlog::info("worker {}: connected to {}: the scheduler answered", worker_id_, opt_.endpoint);
      answered_ = true;
      try {
        handle(std::get<wire::Received>(*got).envelope);
      } catch (const std::exception& e) {
        spdlog::warn("worker {}: dropped {}: {}", worker_id_,
                     log_escape(std::get<wire::Received>(*got).envelope.command, 32), log_escape(e.what()));
      }
    }
  }

  void handle(const msg::Envelope& e) {
    const auto body = msg::parse_body(e);
    if (e.command == P::kHeartbeat) return;
    if (e.command == P::kJob) return on_job(msg::decode_job(body), e.blob);
    if (e.command == P::kAck) return on_ack(msg::decode_ack(body));
    if (e.command == P::kNack) {
      const auto n = msg::decode_nack(body);
      if (n.of == P::kHello) {
        std::string versions;
        for (const int v : n.versions) versions += (versions.empty() ? "" : ", ") + std::to_string(v);
        spdlog::error("worker {}: the scheduler refused this worker's protocol version {}: {} (it speaks {}); "
                      "exiting",
                      worker_id_, P::kVersion, log_escape(n.reason), versions.empty() ? "?" : versions);
        fatal_ = 3;
        return;
      }
      if (n.ref.job_id.empty()) {
        spdlog::warn("worker {}: scheduler refused {}: {}", worker_id_, n.of, log_escape(n.reason));
        if (n.of == P::kReady) waiting_ = false;
        return;
      }
      spdlog::warn("worker {}: scheduler refused {} for job {} attempt {}: {}", worker_id_, n.of, n.ref.job_id,
                   n.ref.attempt, log_escape(n.reason));
      return abandon(n.ref);
    }
    if (e.command == P::kCancel) {
      const auto c = msg::decode_cancel(body);
      spdlog::info("worker {}: job {} cancelled: {}", worker_id_, c.ref.job_id, log_escape(c.reason));
      return abandon(c.ref);
    }
    if (e.command == P::kThreads) {
      // A thread grant for the job we run (the sweep's tail has idle cores
      // on this host); one for another job or attempt is stale and ignored.
      // No answer either way (docs/protocol.md, silences): the thread count
      // changes no bit of the result.
      const auto t = msg::decode_threads(body);
      if (!current_ || !same(*current_, t.ref) || !job_) return;
      const int n = std::min(t.threads, kMaxEngineThreads);
      spdlog::info("worker {}: job {} now on {} engine threads", worker_id_, t.ref.job_id, n);
      job_->set_threads(n);
      return;
    }
    throw msg::MessageError("unexpected command \"" + e.command + "\"");
  }

  void on_job(const msg::Job& j, const std::optional<Blob>& blob) {
    waiting_ = false;
    if (stopping_) {
      // Crossed our exit on the wire: hand it straight back rather than
      // leave it leased to a process that is going away.
      spdlog::info("worker {}: stopping; handing job {} straight back", worker_id_, j.ref.job_id);
      enqueue(msg::encode(msg::Released{j.ref}), j.ref, P::kReleased);
      return;
    }
    if (job_ || current_) {
      // Cannot happen with one ready outstanding; hand it straight back.
      spdlog::warn("worker {}: got job {} while busy; releasing it", worker_id_, j.ref.job_id);
      enqueue(msg::encode(msg::Released{j.ref}), j.ref, P::kReleased);
      return;
    }
    current_ = j.ref;
    discard_ = false;
    progress_.reset();
    std::optional<Configuration> start;
    if (j.warm_start) {
      // Checked on receipt: a start that does not fit the job fails it now,
      // with the field named, instead of coming back as an invalid result.
      try {
        start = warm_start_configuration(j);
      } catch (const std::exception& e) {
        const std::string why = std::string("job.warm_start.configuration: ") + e.what();
        spdlog::warn("worker {}: job {} attempt {}: {}", worker_id_, j.ref.job_id, j.ref.attempt, log_escape(why));
        enqueue(msg::encode(msg::Failed{j.ref, why.substr(0, 4000)}), j.ref, P::kFailed);
        return;
      }
    }
    spdlog::info("worker {}: job {} attempt {} (phi {}, rate {}){}{}", worker_id_, j.ref.job_id, j.ref.attempt,
                 j.spec.phi, j.spec.rate,
                 blob ? ", resuming from checkpoint"
                      : (j.warm_start ? ", warm start from job " + log_escape(j.warm_start->source) : ""),
                 j.note.empty() ? "" : ", " + log_escape(j.note));
    job_ = std::make_unique<JobThread>(exec_, j.spec, blob, std::move(start), opt_.checkpoint_interval_s,
                                       opt_.progress_interval_s, wake_fd_, opt_.threads,
                                       snapshot_writer(j.ref.job_id));
  }

  // The configuration a warm-started job begins from: the XYZ text of the
  // message, which must hold the job's N particles in a box of positive
  // side. Throws with a one-line reason.
  static Configuration warm_start_configuration(const msg::Job& j) {
    std::istringstream in(j.warm_start->configuration);
    Configuration c = io::read_xyz(in, "<warm start from " + j.warm_start->source + ">");
    if (c.size() != j.spec.n)
      throw std::runtime_error(std::to_string(c.size()) + " particles, the job has n = " + std::to_string(j.spec.n));
    if (!(c.L > 0.0)) throw std::runtime_error("box side must be > 0");
    return c;
  }

  // With --snapshot-dir, a job's snapshot goes to DIR/JOB_ID.snapshot.* (the
  // name `rheosweep report` looks for). A failed write is logged and never
  // costs the result.
  std::function<void(const Configuration&)> snapshot_writer(const std::string& job_id) const {
    if (opt_.snapshot_dir.empty()) return {};
    return [dir = opt_.snapshot_dir, job_id, worker = worker_id_](const Configuration& c) {
      try {
        fs::create_directories(dir);
        write_snapshot(c, (fs::path(dir) / (job_id + ".snapshot")).string());
      } catch (const std::exception& e) {
        spdlog::warn("worker {}: snapshot of job {} not written: {}", worker, job_id, e.what());
      }
    };
  }

  void on_ack(const msg::Ack& a) {
    if (outbox_.empty() || !same(outbox_.front().ref, a.ref) || outbox_.front().of != a.of) return;
    unspool(outbox_.front().spool_path);
    outbox_.pop_front();
    if (a.of != P::kCheckpoint) {
      spdlog::info("worker {}: {} of job {} attempt {} acknowledged", worker_id_, a.of, a.ref.job_id, a.ref.attempt);
      finish_job(a.ref);
    }
  }

  // The scheduler no longer wants this attempt: stop and forget it.
  void abandon(const msg::JobRef& ref) {
    for (auto it = outbox_.begin(); it != outbox_.end();) {
      if (same(it->ref, ref)) {
        unspool(it->spool_path);
        it = outbox_.erase(it);
      } else {
        ++it;
      }
    }
    if (current_ && same(*current_, ref)) {
      discard_ = true;
      if (job_) job_->request_stop();
      else finish_job(ref);
    }
  }

  void finish_job(const msg::JobRef& ref) {
    if (current_ && same(*current_, ref) && !job_) {
      current_.reset();
      idle_since_ = steady::now();
    }
  }

  // ---- the job thread's output ----
  void pump_job() {
    if (!job_) return;
    auto posted = job_->take();
    if (posted.progress) progress_ = posted.progress;
    if (!discard_) {
      for (auto& [blob, prog] : posted.checkpoints)
        enqueue_checkpoint(msg::encode(msg::Checkpoint{*current_, prog}, blob), *current_);
    }
    if (!posted.finished) return;
    job_.reset();  // joins; the runner has returned
    const msg::JobRef ref = *current_;
    if (discard_) return finish_job(ref);
    auto& f = *posted.finished;
    if (!f.result) {
      enqueue(msg::encode(msg::Failed{ref, "worker: runner threw: " + f.error}), ref, P::kFailed);
    } else if (stopping_ && f.result->status == Status::budget_exhausted && f.result->reason == "interrupted") {
      enqueue(msg::encode(msg::Released{ref}), ref, P::kReleased);
    } else {
      try {
        msg::ResultMsg m{ref, result_to_json(*f.result), final_state_text(f)};
        enqueue(msg::encode(m), ref, P::kResult, /*spool=*/true);
      } catch (const std::exception& e) {
        enqueue(msg::encode(msg::Failed{ref, std::string("worker: result not representable: ") + e.what()}), ref,
                P::kFailed);
      }
    }
  }

  // The final state as the result carries it (extended XYZ), or "" when the
  // runner gave none or it would not fit the message bound with the result
  // (the chain's next job then starts cold; logged).
  std::string final_state_text(const JobThread::Finished& f) const {
    if (!f.final_state) return {};
    std::ostringstream out;
    io::write_xyz(out, *f.final_state);
    std::string text = out.str();
    if (text.size() > P::kMaxConfigurationBytes) {
      spdlog::warn("worker {}: final state of {} bytes left out of the result (bound {}): a warm start from this "
                   "job is not possible",
                   worker_id_, text.size(), P::kMaxConfigurationBytes);
      return {};
    }
    return text;
  }

  void enqueue_checkpoint(msg::Envelope e, const msg::JobRef& ref) {
    // Only the newest checkpoint matters: replace one not yet sent.
    if (!outbox_.empty() && outbox_.back().of == P::kCheckpoint && !outbox_.back().sent &&
        same(outbox_.back().ref, ref)) {
      outbox_.back().envelope = std::move(e);
      return;
    }
    enqueue(std::move(e), ref, P::kCheckpoint);
  }

  void enqueue(msg::Envelope e, const msg::JobRef& ref, const char* of, bool spool = false) {
    Pending p{std::move(e), ref, of, false, {}, {}};
    if (spool && !opt_.spool_dir.empty()) {
      const std::string path =
          (fs::path(opt_.spool_dir) / (ref.job_id + "." + std::to_string(ref.attempt) + ".result.json")).string();
      if (const std::string why = spool_write(path, p.envelope.body); why.empty()) {
        p.spool_path = path;
      } else {
        // Best effort: the result is still delivered from memory.
        spdlog::warn("worker {}: cannot spool the result of job {} to {}: {}; delivering it from memory only",
                     worker_id_, ref.job_id, path, why);
      }
    }
    outbox_.push_back(std::move(p));
  }

  // Writes `body` to `path` through a temporary file and a rename; "" on
  // success, else why not (nothing left behind).
  static std::string spool_write(const std::string& path, const std::string& body) {
    const std::string tmp = path + ".tmp";
    std::string why;
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) why = "cannot open " + tmp + " for writing";
      else if (!(out << body) || !out.flush()) why = "write to " + tmp + " failed";
      out.close();
      if (why.empty() && out.fail()) why = "closing " + tmp + " failed";
    }
    std::error_code ec;
    if (why.empty()) {
      fs::rename(tmp, path, ec);
      if (ec) why = "rename to " + path + ": " + ec.message();
    }
    if (!why.empty()) {
      std::error_code ignore;
      if (fs::is_regular_file(tmp, ignore)) fs::remove(tmp, ignore);
    }
    return why;
  }

  void unspool(const std::string& path) {
    if (path.empty()) return;
    std::error_code ec;
    fs::remove(path, ec);
    if (ec) spdlog::warn("worker {}: cannot remove spool file {}: {}", worker_id_, path, ec.message());
  }

  // Results that a previous run of this worker could not deliver.
  void load_spool() {
    if (opt_.spool_dir.empty()) return;
    std::error_code ec;
    fs::create_directories(opt_.spool_dir, ec);
    if (ec) {
      spdlog::warn("worker {}: spool directory {}: {}; results will not be spooled", worker_id_, opt_.spool_dir,
                   ec.message());
      return;
    }
    for (const auto& entry : fs::directory_iterator(opt_.spool_dir, ec)) {
      const std::string path = entry.path().string();
      if (path.size() < 12 || path.substr(path.size() - 12) != ".result.json") continue;
      std::ifstream in(path);
      std::stringstream ss;
      ss << in.rdbuf();
      msg::Envelope e{P::kResult, ss.str(), std::nullopt};
      try {
        const auto m = msg::decode_result(msg::parse_body(e));
        outbox_.push_back(Pending{e, m.ref, P::kResult, false, {}, path});
        spdlog::info("worker {}: delivering spooled result of job {} attempt {}", worker_id_, m.ref.job_id,
                     m.ref.attempt);
      } catch (const std::exception& ex) {
        spdlog::warn("worker {}: ignoring spool file {}: {}", worker_id_, path, log_escape(ex.what()));
      }
    }
  }

  void pump_outbox() {
    if (!sock_ || outbox_.empty()) return;
    Pending& head = outbox_.front();
    const auto now = steady::now();
    if (head.sent && now - head.sent_at < P::kResendInterval) return;
    if (wire::send(*sock_, head.envelope)) {
      head.sent = true;
      head.sent_at = now;
    }
  }

  void beat() {
    const auto now = steady::now();
    if (!sock_ || now < next_beat_) return;
    next_beat_ = now + P::kHeartbeatInterval;
    msg::Heartbeat hb;
    // Only a running job renews its lease: once the runner has returned, the
    // result (sent first after any reconnect) settles the job.
    if (current_ && job_) {
      hb.job = *current_;
      hb.progress = progress_;
    }
    wire::send(*sock_, msg::encode(hb));
  }

  void ask_for_work() {
    if (!sock_ || waiting_ || job_ || current_ || !outbox_.empty() || stopping_) return;
    // Hello again first: a scheduler restarted behind the same endpoint
    // (libzmq reconnects silently) then knows this connection at once.
    wire::send(*sock_, hello());
    if (wire::send(*sock_, msg::encode(msg::Ready{}))) waiting_ = true;
  }

  std::optional<int> maybe_exit() {
    if (fatal_) return fatal_;
    if (opt_.parent_pid > 0 && getppid() != opt_.parent_pid) {
      // The spawning `rheosweep run` is gone, and its broker with it: there
      // is nobody to hand the job back to, so stop at once (its lease
      // expires; the next run resumes it from its last stored checkpoint).
      spdlog::warn("worker {}: parent process {} is gone; exiting", worker_id_, opt_.parent_pid);
      if (job_) job_->request_stop();
      return 1;
    }
    const auto now = steady::now();
    const bool idle = !job_ && !current_ && outbox_.empty();
    if (stop_ && !stopping_) {
      spdlog::info("worker {}: stop requested{}", worker_id_, job_ ? "; checkpointing and handing the job back" : "");
      begin_stop(now);
    }
    if (!stopping_ && idle && opt_.idle_exit_s &&
        now - idle_since_ > std::chrono::milliseconds(static_cast<long>(*opt_.idle_exit_s * 1000))) {
      spdlog::info("worker {}: no job for {} s; exiting", worker_id_, *opt_.idle_exit_s);
      begin_stop(now);
    }
    if (stopping_ && idle && now >= linger_until_) return 0;
    if (stopping_ && now > stop_deadline_) {
      spdlog::warn("worker {}: no ack within {} s; exiting (the lease will expire)", worker_id_, opt_.shutdown_grace_s);
      return 0;
    }
    return std::nullopt;
  }

  void begin_stop(steady::time_point now) {
    stopping_ = true;
    stop_deadline_ = now + std::chrono::milliseconds(static_cast<long>(opt_.shutdown_grace_s * 1000));
    // With a ready outstanding, a job may already be on its way: listen a
    // moment longer so that it is handed back instead of left leased.
    linger_until_ = waiting_ && sock_ ? now + std::chrono::milliseconds(200) : now;
    if (job_) job_->request_stop();
  }

  const WorkerOptions opt_;
  const std::atomic<bool>& stop_;
  JobExecutor exec_;
  zmq::context_t ctx_;
  std::unique_ptr<zmq::socket_t> sock_;
  int wake_fd_;
  std::string worker_id_, server_key_, public_key_, secret_key_;
  static constexpr std::chrono::seconds kSuspendedAfter{5};
  steady::time_point last_turn_, last_parent_look_;
  steady::time_point last_heard_, last_heard_any_, next_beat_, reconnect_at_, idle_since_, stop_deadline_, linger_until_;
  bool answered_ = false;  // the scheduler has answered on this connection
  std::chrono::milliseconds backoff_ = P::kReconnectInitial;
  bool waiting_ = false, stopping_ = false, discard_ = false;
  std::unique_ptr<JobThread> job_;
  std::optional<msg::JobRef> current_;
  std::optional<Progress> progress_;
  std::deque<Pending> outbox_;
  bool ever_connected_ = false;
  std::optional<int> fatal_;  // exit now with this code
};

}  // namespace

int run_worker(const WorkerOptions& options, const std::atomic<bool>& stop, JobExecutor executor) {
  if (options.endpoint.empty()) {
    spdlog::error("--connect: an endpoint is required (e.g. tcp://host:5555 or ipc:///path)");
    return 2;
  }
  if (options.server_key_file.empty() != options.key_file.empty()) {
    spdlog::error("--server-key and --key: CURVE needs both (the scheduler's public key and this worker's secret)");
    return 2;
  }
  if (!(options.checkpoint_interval_s > 0)) {
    spdlog::error("--checkpoint-interval: must be > 0 seconds (got {})", options.checkpoint_interval_s);
    return 2;
  }
  if (options.parent_pid > 0) {
    // SIGTERM when the parent dies: the worker stops as on Ctrl-C. A parent
    // already gone before prctl took effect is caught by getppid().
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != options.parent_pid) {
      spdlog::error("--parent-pid {}: that process is gone; exiting", options.parent_pid);
      return 1;
    }
  }
  if (options.threads < 1 || options.threads > kMaxEngineThreads) {
    spdlog::error("--threads: must be in [1, {}] (got {})", kMaxEngineThreads, options.threads);
    return 2;
  }
  try {
    // Checked before connecting: a bad RHEO_SIMD would otherwise make every
    // job this worker takes come back invalid.
    (void)engine::default_simd_path();
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  try {
    Session s(options, stop, std::move(executor));
    return s.run();
  } catch (const curve::KeyError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const zmq::error_t& e) {
    spdlog::error("--connect {}: {}", options.endpoint, e.what());
    return 2;
  } catch (const std::exception& e) {
    // Nothing may end the worker with std::terminate: a pending result is
    // lost anyway, but the exit is clean and says why.
    spdlog::error("worker: {}", log_escape(e.what()));
    return 1;
  }
}

int connect_command(const WorkerOptions& options) {
  // stdout stays free for programs; the conversation is logged on stderr.
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("worker", std::make_shared<spdlog::sinks::stderr_color_sink_mt>()));
  const auto& stop = install_stop_signals();
  return run_worker(options, stop);
}

}  // namespace rheo

#include "gl/common_worker.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <type_traits>
#include <typeindex>

#include "core/errors.hpp"

namespace glp::gl {
namespace {

using clock_type = std::chrono::steady_clock;

std::atomic<bool> g_enabled{false};
std::atomic<size_t> g_recycle{400};

// ---- bytes on the socket --------------------------------------------------------

static_assert(std::is_trivially_copyable_v<LightingState>);
static_assert(std::is_trivially_copyable_v<Pass>);

struct Writer {
  std::vector<char> bytes;
  template <class T> void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const char* p = reinterpret_cast<const char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  template <class T> void putVector(const std::vector<T>& v) {
    put<uint64_t>(v.size());
    const char* p = reinterpret_cast<const char*>(v.data());
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(T));
  }
  void putString(const std::string& s) {
    put<uint64_t>(s.size());
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
};

struct Reader {
  const char* p;
  const char* end;
  void need(size_t n) const {
    if (size_t(end - p) < n) throw std::runtime_error("worker protocol: message truncated");
  }
  template <class T> T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
  }
  template <class T> void getVector(std::vector<T>& v) {
    const uint64_t n = get<uint64_t>();
    if (n > size_t(end - p) / sizeof(T)) throw std::runtime_error("worker protocol: message truncated");
    v.resize(n);
    if (n != 0) std::memcpy(v.data(), p, n * sizeof(T));  // an empty vector's data() may be null
    p += n * sizeof(T);
  }
  std::string getString() {
    const uint64_t n = get<uint64_t>();
    need(n);
    std::string s(p, n);
    p += n;
    return s;
  }
};

std::vector<char> encodeJob(const Scene& scene, const SampleSet& s, const std::vector<Pass>& passes,
                            size_t float_count) {
  Writer w;
  w.put<uint64_t>(float_count);
  w.putString(scene.name);
  w.put(scene.width);
  w.put(scene.height);
  w.put(scene.eyeFromObject);
  w.put(scene.clipFromEye);
  w.put(scene.state);
  w.put(s.width);
  w.put(s.height);
  w.put(s.offset_x);
  w.put(s.offset_y);
  w.putVector(s.px);
  w.putVector(s.py);
  for (auto* arr : {&s.pos_obj, &s.nrm_obj, &s.tri_a_obj, &s.tri_b_obj})
    for (const auto& v : *arr) w.putVector(v);
  for (const auto& v : s.color) w.putVector(v);
  w.putVector(s.front_facing);
  w.put(s.front_face_cw);
  w.put(s.point_size);
  w.putVector(s.triangle);
  w.put(s.normal_type);
  w.put(s.color_type);
  for (const auto& v : s.nrm_int) w.putVector(v);
  for (const auto& v : s.color_int) w.putVector(v);
  w.putVector(passes);
  return std::move(w.bytes);
}

WorkerJob decodeJob(const std::vector<char>& bytes, size_t& float_count) {
  Reader r{bytes.data(), bytes.data() + bytes.size()};
  WorkerJob job;
  float_count = r.get<uint64_t>();
  job.scene.name = r.getString();
  job.scene.width = r.get<int>();
  job.scene.height = r.get<int>();
  job.scene.eyeFromObject = r.get<glm::dmat4>();
  job.scene.clipFromEye = r.get<glm::dmat4>();
  job.scene.state = r.get<LightingState>();
  SampleSet& s = job.samples;
  s.width = r.get<int>();
  s.height = r.get<int>();
  s.offset_x = r.get<double>();
  s.offset_y = r.get<double>();
  r.getVector(s.px);
  r.getVector(s.py);
  for (auto* arr : {&s.pos_obj, &s.nrm_obj, &s.tri_a_obj, &s.tri_b_obj})
    for (auto& v : *arr) r.getVector(v);
  for (auto& v : s.color) r.getVector(v);
  r.getVector(s.front_facing);
  s.front_face_cw = r.get<bool>();
  s.point_size = r.get<int>();
  r.getVector(s.triangle);
  s.normal_type = r.get<AttribType>();
  s.color_type = r.get<AttribType>();
  for (auto& v : s.nrm_int) r.getVector(v);
  for (auto& v : s.color_int) r.getVector(v);
  r.getVector(job.passes);
  return job;
}

enum : int32_t { kDone = 1, kUnavailable = 2, kError = 3 };

// ---- whole messages: a uint64 length, then the bytes ------------------------------

bool sendAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= size_t(k);
  }
  return true;
}

bool sendMessage(int fd, const std::vector<char>& bytes) {
  const uint64_t n = bytes.size();
  return sendAll(fd, reinterpret_cast<const char*>(&n), sizeof n) && sendAll(fd, bytes.data(), bytes.size());
}

enum class ReadResult { Ok, Closed, Timeout };

/// Reads exactly n bytes; with a deadline, polls so that a hung peer is noticed.
ReadResult readAll(int fd, char* p, size_t n, const clock_type::time_point* deadline) {
  while (n > 0) {
    if (deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(*deadline - clock_type::now()).count();
      if (left <= 0) return ReadResult::Timeout;
      pollfd pfd{fd, POLLIN, 0};
      const int r = ::poll(&pfd, 1, int(std::min<long long>(left, 1000)));
      if (r < 0 && errno == EINTR) continue;
      if (r == 0) continue;
      if (r < 0) return ReadResult::Closed;
    }
    const ssize_t k = ::recv(fd, p, n, 0);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return ReadResult::Closed;
    p += k;
    n -= size_t(k);
  }
  return ReadResult::Ok;
}

ReadResult readMessage(int fd, std::vector<char>& bytes, const clock_type::time_point* deadline) {
  uint64_t n = 0;
  ReadResult r = readAll(fd, reinterpret_cast<char*>(&n), sizeof n, deadline);
  if (r != ReadResult::Ok) return r;
  bytes.resize(n);
  return readAll(fd, bytes.data(), n, deadline);
}

// ---- the child ------------------------------------------------------------------

void childSetup(const IsolateOptions& o, int keep_fd) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the parent
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);  // a driver crash should not write a core file
  // Sockets of other workers must not stay open here: their children would then never
  // see the parent's end close.
  for (int fd = 3; fd < 1024; ++fd)
    if (fd != keep_fd) ::close(fd);
  applyEnvironment(o.env);  // the evaluator's and the driver environment (withDriverEnvironment)
}

// The context a worker keeps, and what lives with it.
struct KeptContext {
  std::string key;
  std::shared_ptr<GlContext> ctx;
  std::map<std::type_index, std::shared_ptr<void>> attachments;
  void drop() {
    attachments.clear();
    ctx.reset();
    key.clear();
  }
};
bool g_in_worker = false;
KeptContext& keptContext() {
  static KeptContext* k = new KeptContext;  // the worker exits with _exit: never destroyed
  return *k;
}

// Takes its arguments by value: they are copied before anything else runs in the
// child. The caller's copies live on another thread's stack, and glibc hands the stacks
// of threads that do not exist in a forked child to the next pthread_create there (the
// driver's threads), which would overwrite them.
[[noreturn]] void workerMain(const IsolateOptions o, const Replay replay, int fd, pid_t parent) {
  childSetup(o, fd);
  if (getppid() != parent) _exit(0);  // the parent died before PR_SET_PDEATHSIG took effect
  g_in_worker = true;
  std::vector<char> request;
  for (;;) {
    if (readMessage(fd, request, nullptr) != ReadResult::Ok) _exit(0);  // the parent closed: done
    int32_t state = kDone;
    std::string error;
    RenderOutput out;
    std::vector<float> data;
    try {
      size_t float_count = 0;
      const WorkerJob job = decodeJob(request, float_count);
      out = replay(job.scene, job.samples, job.passes);
      data.reserve(float_count);
      for (const auto& pass : out.passes) data.insert(data.end(), pass.begin(), pass.end());
    } catch (const BackendUnavailable& e) {
      state = kUnavailable;
      error = e.what();
    } catch (const std::exception& e) {
      state = kError;
      error = e.what();
    } catch (...) {
      state = kError;
      error = "unknown exception in the worker";
    }
    if (state != kDone) keptContext().drop();  // the next job starts from a fresh context
    Writer w;
    w.put(state);
    w.put(out.setup_ms);
    w.put(out.render_ms);
    w.put(out.readback_ms);
    w.put(out.context_ms);
    w.put(out.compile_ms);
    w.put(out.programs_compiled);
    w.putVector(out.frame_draw_ms);
    w.putVector(out.frame_readback_ms);
    w.putString(out.renderer);
    w.putString(out.version);
    w.putString(error);
    w.putVector(data);
    if (!sendMessage(fd, w.bytes)) _exit(0);
  }
}

// ---- forking from one long-lived thread -------------------------------------------

class Forker {
 public:
  static Forker& instance() {
    static Forker* f = new Forker;  // never destroyed: its thread lives until exit
    return *f;
  }
  /// Forks; the child runs `child` (which must not return). Returns the pid or -1 (errno set).
  pid_t fork(const std::function<void()>& child) {
    Request r{&child};
    std::unique_lock<std::mutex> lk(m_);
    queue_.push_back(&r);
    cv_.notify_all();
    cv_.wait(lk, [&] { return r.done; });
    errno = r.err;
    return r.pid;
  }

 private:
  struct Request {
    const std::function<void()>* child;
    pid_t pid = -1;
    int err = 0;
    bool done = false;
  };
  Forker() {
    std::thread([this] { loop(); }).detach();
  }
  void loop() {
    std::unique_lock<std::mutex> lk(m_);
    for (;;) {
      cv_.wait(lk, [&] { return !queue_.empty(); });
      Request* r = queue_.front();
      queue_.pop_front();
      const pid_t pid = ::fork();
      if (pid == 0) {
        (*r->child)();
        _exit(0);
      }
      r->pid = pid;
      r->err = pid < 0 ? errno : 0;
      r->done = true;
      cv_.notify_all();
    }
  }
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Request*> queue_;
};

// ---- the parent's pool ---------------------------------------------------------------

struct Worker {
  pid_t pid = -1;
  int fd = -1;
  size_t jobs = 0;
};

std::mutex g_pool_mutex;
std::map<std::string, std::vector<Worker>> g_idle;  // by evaluator id
WorkerStats g_stats;

std::string signalText(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = strsignal(sig);
    return "crashed with signal " + std::to_string(sig) + " (" + (name ? name : "?") + ")";
  }
  return "exited with status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
         " before reporting a result";
}

/// Waits up to `seconds` for the child to exit, then kills it. Returns its status.
int reap(pid_t pid, double seconds) {
  int status = 0;
  const auto deadline = clock_type::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) return status;
    if (clock_type::now() >= deadline) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void retire(Worker& w, double grace_s) {
  if (w.fd >= 0) ::close(w.fd);
  if (w.pid > 0) reap(w.pid, grace_s);
  w.fd = -1;
  w.pid = -1;
}

Worker startWorker(const IsolateOptions& options, const Replay& replay) {
  const IsolateOptions o = withDriverEnvironment(options);
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw BackendError(o.backend, std::string("socketpair failed: ") + std::strerror(errno));
  const pid_t parent = getpid();
  const int child_fd = sv[1];
  const std::function<void()> child = [&o, &replay, child_fd, parent] { workerMain(o, replay, child_fd, parent); };
  const pid_t pid = Forker::instance().fork(child);
  ::close(sv[1]);
  if (pid < 0) {
    ::close(sv[0]);
    throw BackendError(o.backend, std::string("fork failed: ") + std::strerror(errno));
  }
  std::lock_guard<std::mutex> lk(g_pool_mutex);
  ++g_stats.started;
  return Worker{pid, sv[0], 0};
}

IsolatedResult runInWorker(const IsolateOptions& o, const Scene& scene, const SampleSet& samples,
                           const std::vector<Pass>& passes, size_t float_count, const Replay& replay) {
  Worker w;
  {
    std::lock_guard<std::mutex> lk(g_pool_mutex);
    auto& idle = g_idle[o.backend];
    if (!idle.empty()) {
      w = idle.back();
      idle.pop_back();
    }
  }
  if (w.pid < 0) w = startWorker(o, replay);

  const std::vector<char> request = encodeJob(scene, samples, passes, float_count);
  const clock_type::time_point deadline =
      clock_type::now() + std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(o.timeout_s));
  std::vector<char> reply;
  ReadResult rr = ReadResult::Closed;
  if (sendMessage(w.fd, request)) rr = readMessage(w.fd, reply, &deadline);
  if (rr == ReadResult::Timeout) {
    kill(w.pid, SIGKILL);
    retire(w, 5);
    {
      std::lock_guard<std::mutex> lk(g_pool_mutex);
      ++g_stats.timed_out;
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "timeout after %g s (worker killed)", o.timeout_s);
    throw BackendError(o.backend, buf, Outcome::Timeout);
  }
  if (rr == ReadResult::Closed) {
    ::close(w.fd);
    const int status = reap(w.pid, 2);
    {
      std::lock_guard<std::mutex> lk(g_pool_mutex);
      ++g_stats.crashed;
    }
    throw BackendError(o.backend, signalText(status), Outcome::Crash);
  }

  Reader r{reply.data(), reply.data() + reply.size()};
  IsolatedResult res;
  const int32_t state = r.get<int32_t>();
  res.setup_ms = r.get<double>();
  res.render_ms = r.get<double>();
  res.readback_ms = r.get<double>();
  res.context_ms = r.get<double>();
  res.compile_ms = r.get<double>();
  res.programs_compiled = r.get<int>();
  r.getVector(res.frame_draw_ms);
  r.getVector(res.frame_readback_ms);
  res.renderer = r.getString();
  res.version = r.getString();
  const std::string error = r.getString();
  r.getVector(res.data);
  ++w.jobs;
  {
    std::lock_guard<std::mutex> lk(g_pool_mutex);
    ++g_stats.jobs;
    const size_t limit = g_recycle;
    if (limit > 0 && w.jobs >= limit) ++g_stats.recycled;
    else g_idle[o.backend].push_back(w), w = Worker{};
  }
  if (w.pid > 0) retire(w, 1);  // recycled: a fresh worker takes the next job
  if (state == kUnavailable) throw BackendUnavailable(o.backend, error);
  if (state != kDone) throw BackendError(o.backend, error);
  if (res.data.size() != float_count)
    throw BackendError(o.backend, "worker returned " + std::to_string(res.data.size()) + " floats, expected " +
                                      std::to_string(float_count));
  return res;
}

}  // namespace

void setPersistentWorkers(bool on) { g_enabled = on; }
bool persistentWorkersEnabled() { return g_enabled; }
void setWorkerRecycleJobs(size_t jobs) { g_recycle = jobs; }
bool inWorker() { return g_in_worker; }

IsolatedResult runEvaluatorBody(const IsolateOptions& o, size_t float_count,
                                const std::function<void(ChildOutput&)>& body, const Scene& scene,
                                const SampleSet& samples, const std::vector<Pass>& passes, const Replay& replay) {
  if (!g_in_worker) {
    if (g_enabled) return runInWorker(o, scene, samples, passes, float_count, replay);
    return runIsolated(o, float_count, body);
  }
  // In the worker (replaying a job): the body runs here.
  IsolatedResult res;
  res.data.assign(float_count, 0.0f);
  ChildOutput out;
  out.data = res.data.data();
  out.count = float_count;
  body(out);
  res.renderer = out.renderer;
  res.version = out.version;
  res.setup_ms = out.setup_ms;
  res.render_ms = out.render_ms;
  res.readback_ms = out.readback_ms;
  res.context_ms = out.context_ms;
  res.compile_ms = out.compile_ms;
  res.programs_compiled = out.programs_compiled;
  res.frame_draw_ms = out.frame_draw_ms;
  res.frame_readback_ms = out.frame_readback_ms;
  return res;
}

std::shared_ptr<GlContext> reuseContext(const std::string& key, const std::function<std::unique_ptr<GlContext>()>& make) {
  if (!g_in_worker) return std::shared_ptr<GlContext>(make());
  KeptContext& k = keptContext();
  if (k.ctx && k.key == key) return k.ctx;
  k.drop();
  k.ctx = std::shared_ptr<GlContext>(make());
  k.key = key;
  return k.ctx;
}

std::shared_ptr<void>& contextAttachmentSlot(const std::type_info& type) {
  if (g_in_worker) return keptContext().attachments[std::type_index(type)];
  // A per-render child renders once: its attachments live as long as the process.
  static auto* process = new std::map<std::type_index, std::shared_ptr<void>>;
  return (*process)[std::type_index(type)];
}

void stopWorkers() {
  std::map<std::string, std::vector<Worker>> idle;
  {
    std::lock_guard<std::mutex> lk(g_pool_mutex);
    idle.swap(g_idle);
  }
  // Every worker told first (its socket closed: it exits), then each waited for, so that
  // they end side by side.
  for (auto& [id, list] : idle)
    for (Worker& w : list)
      if (w.fd >= 0) ::close(w.fd), w.fd = -1;
  for (auto& [id, list] : idle)
    for (Worker& w : list) retire(w, 1);
}

WorkerStats workerStats() {
  std::lock_guard<std::mutex> lk(g_pool_mutex);
  return g_stats;
}

std::string runIsolatedText(const IsolateOptions& options, const std::function<std::string()>& body) {
  const IsolateOptions o = withDriverEnvironment(options);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw BackendError(o.backend, std::string("pipe failed: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw BackendError(o.backend, std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    childSetup(o, fds[1]);
    std::string text;
    char tag = 'E';
    try {
      text = body();
      tag = 'O';
    } catch (const BackendUnavailable& e) {
      tag = 'U';
      text = e.what();
    } catch (const std::exception& e) {
      text = e.what();
    }
    text.insert(text.begin(), tag);
    const char* p = text.data();
    size_t n = text.size();
    while (n > 0) {
      const ssize_t k = ::write(fds[1], p, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) break;
      p += k;
      n -= size_t(k);
    }
    _exit(0);
  }
  ::close(fds[1]);
  std::string text;
  const auto deadline = clock_type::now() + std::chrono::duration<double>(o.timeout_s);
  bool timed_out = false;
  char buf[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock_type::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd pfd{fds[0], POLLIN, 0};
    const int pr = ::poll(&pfd, 1, int(std::min<long long>(left, 1000)));
    if (pr < 0 && errno == EINTR) continue;
    if (pr == 0) continue;
    const ssize_t k = ::read(fds[0], buf, sizeof buf);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    text.append(buf, size_t(k));
  }
  ::close(fds[0]);
  if (timed_out) kill(pid, SIGKILL);
  const int status = reap(pid, 2);
  if (timed_out) {
    char msg[64];
    std::snprintf(msg, sizeof msg, "timeout after %g s (worker killed)", o.timeout_s);
    throw BackendError(o.backend, msg, Outcome::Timeout);
  }
  if (text.empty()) throw BackendError(o.backend, signalText(status), Outcome::Crash);
  const char tag = text[0];
  text.erase(text.begin());
  if (tag == 'U') throw BackendUnavailable(o.backend, text);
  if (tag != 'O') throw BackendError(o.backend, text);
  return text;
}

}  // namespace glp::gl

#include "gl/common_isolate.hpp"

#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <thread>

#include "core/errors.hpp"

namespace glp::gl {
namespace {

std::mutex& driverEnvMutex() {
  static std::mutex m;
  return m;
}
std::vector<std::pair<std::string, std::string>>& driverEnvStore() {
  static std::vector<std::pair<std::string, std::string>> env;
  return env;
}

enum : int { kRunning = 0, kDone = 1, kUnavailable = 2, kError = 3 };

/// The shared page(s) in front of the floats. Written by the child only.
struct Header {
  std::atomic<int> state;
  double setup_ms, render_ms, readback_ms;
  double context_ms, compile_ms;
  int programs_compiled;
  size_t frames;  // timed frames in frame_draw_ms / frame_readback_ms
  double frame_draw_ms[kMaxTimedFrames], frame_readback_ms[kMaxTimedFrames];
  char renderer[256];
  char version[256];
  char error[4096];
};
static_assert(std::atomic<int>::is_always_lock_free);

constexpr size_t kDataOffset = (sizeof(Header) + 63) / 64 * 64;

void copyText(char* dst, size_t cap, const std::string& s) {
  const size_t n = std::min(cap - 1, s.size());
  std::memcpy(dst, s.data(), n);
  dst[n] = '\0';
}

/// The child's whole life: environment, body, report, _exit (no atexit handlers,
/// no stdio flush of buffers copied from the parent, no static destructors).
[[noreturn]] void childMain(const IsolateOptions& o, Header* h, float* data, size_t count,
                            const std::function<void(ChildOutput&)>& body) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the parent
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);   // a driver crash should not write a core file
  int state = kDone;
  try {
    applyEnvironment(o.env);
    ChildOutput out;
    out.data = data;
    out.count = count;
    body(out);
    h->setup_ms = out.setup_ms;
    h->render_ms = out.render_ms;
    h->readback_ms = out.readback_ms;
    h->context_ms = out.context_ms;
    h->compile_ms = out.compile_ms;
    h->programs_compiled = out.programs_compiled;
    h->frames = std::min({out.frame_draw_ms.size(), out.frame_readback_ms.size(), kMaxTimedFrames});
    std::copy_n(out.frame_draw_ms.begin(), h->frames, h->frame_draw_ms);
    std::copy_n(out.frame_readback_ms.begin(), h->frames, h->frame_readback_ms);
    copyText(h->renderer, sizeof h->renderer, out.renderer);
    copyText(h->version, sizeof h->version, out.version);
  } catch (const BackendUnavailable& e) {
    state = kUnavailable;
    copyText(h->error, sizeof h->error, e.what());
  } catch (const std::exception& e) {
    state = kError;
    copyText(h->error, sizeof h->error, e.what());
  } catch (...) {
    state = kError;
    copyText(h->error, sizeof h->error, "unknown exception in the isolated child");
  }
  h->state.store(state, std::memory_order_release);
  _exit(0);
}

}  // namespace

void setDriverEnvironment(std::vector<std::pair<std::string, std::string>> env) {
  std::lock_guard<std::mutex> lock(driverEnvMutex());
  driverEnvStore() = std::move(env);
}

std::vector<std::pair<std::string, std::string>> driverEnvironment() {
  std::lock_guard<std::mutex> lock(driverEnvMutex());
  return driverEnvStore();
}

IsolateOptions driverIsolateOptions(const std::string& backend, const std::string& driver, double timeout_s, bool egl) {
  IsolateOptions o;
  o.backend = backend;
  o.timeout_s = timeout_s;
  if (driver.empty()) return o;
  o.env = {{"GALLIUM_DRIVER", driver}, {"LIBGL_ALWAYS_SOFTWARE", "1"}};
  const char* mesa_vendor = "/usr/share/glvnd/egl_vendor.d/50_mesa.json";
  if (egl && !std::getenv("__EGL_VENDOR_LIBRARY_FILENAMES") && access(mesa_vendor, R_OK) == 0)
    o.env.emplace_back("__EGL_VENDOR_LIBRARY_FILENAMES", mesa_vendor);
  return o;
}

IsolateOptions withDriverEnvironment(const IsolateOptions& o) {
  IsolateOptions r = o;
  for (auto& kv : driverEnvironment()) r.env.push_back(std::move(kv));
  return r;
}

void applyEnvironment(const std::vector<std::pair<std::string, std::string>>& env) {
  for (const auto& [name, value] : env) {
    if (value.empty()) unsetenv(name.c_str());
    else setenv(name.c_str(), value.c_str(), 1);
  }
}

IsolatedResult runIsolated(const IsolateOptions& options, size_t float_count,
                           const std::function<void(ChildOutput&)>& body) {
  const IsolateOptions o = withDriverEnvironment(options);
  const size_t bytes = kDataOffset + float_count * sizeof(float);
  void* mem = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (mem == MAP_FAILED)
    throw BackendError(o.backend, "mmap of " + std::to_string(bytes) + " bytes failed: " + std::strerror(errno));
  struct Unmap {
    void* p;
    size_t n;
    ~Unmap() { munmap(p, n); }
  } unmap{mem, bytes};
  // Anonymous mappings start zeroed, so state == kRunning and the floats are 0.
  Header* h = new (mem) Header;
  h->state.store(kRunning);
  float* data = reinterpret_cast<float*>(static_cast<char*>(mem) + kDataOffset);

  const pid_t pid = fork();
  if (pid < 0) throw BackendError(o.backend, std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) childMain(o, h, data, float_count, body);

  // Parent: poll until the child exits or the deadline passes.
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::duration<double>(o.timeout_s);
  auto nap = std::chrono::microseconds(200);
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR)
      throw BackendError(o.backend, std::string("waitpid failed: ") + std::strerror(errno));
    if (clock::now() >= deadline) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      char buf[64];
      std::snprintf(buf, sizeof buf, "timeout after %g s (worker killed)", o.timeout_s);
      throw BackendError(o.backend, buf, Outcome::Timeout);
    }
    std::this_thread::sleep_for(nap);
    nap = std::min(nap * 2, std::chrono::microseconds(20000));
  }

  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = strsignal(sig);
    throw BackendError(o.backend, "crashed with signal " + std::to_string(sig) + " (" +
                                      (name ? name : "?") + ")", Outcome::Crash);
  }
  const int state = h->state.load(std::memory_order_acquire);
  if (state == kRunning)
    throw BackendError(o.backend, "exited with status " +
                                      std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                                      " before reporting a result", Outcome::Crash);
  if (state == kUnavailable) throw BackendUnavailable(o.backend, h->error);
  if (state == kError) throw BackendError(o.backend, h->error);

  IsolatedResult res;
  res.data.assign(data, data + float_count);
  res.renderer = h->renderer;
  res.version = h->version;
  res.setup_ms = h->setup_ms;
  res.render_ms = h->render_ms;
  res.readback_ms = h->readback_ms;
  res.context_ms = h->context_ms;
  res.compile_ms = h->compile_ms;
  res.programs_compiled = h->programs_compiled;
  res.frame_draw_ms.assign(h->frame_draw_ms, h->frame_draw_ms + h->frames);
  res.frame_readback_ms.assign(h->frame_readback_ms, h->frame_readback_ms + h->frames);
  return res;
}

}  // namespace glp::gl

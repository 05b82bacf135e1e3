#include "services/dds/shutdown.hpp"

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <pthread.h>
#include <thread>

namespace swarmtwin {

namespace {
// Never destroyed: the signal thread is detached and may still be notifying while the program's
// static objects are torn down at exit (ThreadSanitizer caught the condition variable destroyed
// under a running notify_all).
std::mutex& Mutex() {
  static auto* mutex = new std::mutex;
  return *mutex;
}
std::condition_variable& Cv() {
  static auto* cv = new std::condition_variable;
  return *cv;
}
std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};
std::once_flag g_once;
}  // namespace

void ShutdownSignal::Install() {
  std::call_once(g_once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      int signal = 0;
      while (sigwait(&set, &signal) == 0) {
        g_signal = signal;
        Request();
      }
    }).detach();
  });
}

bool ShutdownSignal::requested() { return g_requested; }

int ShutdownSignal::signal_number() { return g_signal; }

void ShutdownSignal::Request() {
  {
    std::lock_guard lock(Mutex());
    g_requested = true;
  }
  Cv().notify_all();
}

bool ShutdownSignal::WaitFor(std::chrono::milliseconds timeout) {
  std::unique_lock lock(Mutex());
  return Cv().wait_for(lock, timeout, [] { return g_requested.load(); });
}

}  // namespace swarmtwin

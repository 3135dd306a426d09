#pragma once
// Publishing out of the control thread (docs/ros.md, "The 1 kHz path"):
// roscpp's publish() serializes into a freshly allocated buffer, so the cycle
// hands each message to a PublishThread instead, through a LatestMessage (a
// triple buffer: the writer never waits, never allocates once the buffers are
// sized, and the reader always gets the latest complete message; a message the
// reader had no time for is overwritten and counted, as a slow network would
// drop it). The thread publishes what is fresh, in the order the channels were
// added, at normal priority. realtime_tools' RealtimePublisher does this job on
// a ros_control robot; it is not packaged for Debian.
#include <pthread.h>
#include <sched.h>
#include <semaphore.h>

#include <atomic>
#include <cerrno>
#include <ctime>
#include <functional>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

namespace omniwbc::ros_adapter {

/// One writer (the control thread), one reader (the publish thread).
template <class Msg>
class LatestMessage {
 public:
  explicit LatestMessage(const Msg& prototype) : buffers_{prototype, prototype, prototype} {}

  /// Start-up only: f(msg) on each of the three buffers (e.g. to reserve the
  /// capacity of a string the cycle may lengthen, so that copying into it never allocates).
  template <class F>
  void forEachBuffer(F f) {
    for (Msg& m : buffers_) f(m);
  }

  /// Writer: the buffer to fill, then commit() it.
  Msg& back() noexcept { return buffers_[back_]; }
  /// Writer: hands back() to the reader; true if the previous one was not taken.
  bool commit() noexcept {
    const unsigned previous = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = previous & kIndex;
    const bool overwritten = (previous & kFresh) != 0;
    if (overwritten) overwritten_.fetch_add(1, std::memory_order_relaxed);
    return overwritten;
  }
  /// Reader: the latest committed message, or nullptr if none since the last take().
  const Msg* take() noexcept {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return nullptr;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return &buffers_[front_];
  }
  /// Messages overwritten before the reader took them.
  unsigned long overwritten() const noexcept { return overwritten_.load(std::memory_order_relaxed); }

 private:
  static constexpr unsigned kIndex = 3, kFresh = 4;
  Msg buffers_[3];
  unsigned back_ = 0, front_ = 1;        // each owned by one side
  std::atomic<unsigned> middle_{2};      // the buffer in between, with the fresh bit
  std::atomic<unsigned long> overwritten_{0};
};

class PublishThread {
 public:
  PublishThread() { sem_init(&wake_, 0, 0); }
  ~PublishThread() {
    stop();
    sem_destroy(&wake_);
  }
  PublishThread(const PublishThread&) = delete;
  PublishThread& operator=(const PublishThread&) = delete;

  /// Start-up, before start(): a channel whose fresh messages go to `publish`.
  template <class Msg>
  LatestMessage<Msg>& add(const Msg& prototype, std::function<void(const Msg&)> publish) {
    auto c = std::make_unique<Channel<Msg>>(prototype, std::move(publish));
    LatestMessage<Msg>& slot = c->slot;
    channels_.push_back(std::move(c));
    return slot;
  }

  void start() {
    running_.store(true);
    thread_ = std::thread([this] { run(); });
  }
  /// Publishes what is left, then joins.
  void stop() {
    if (!thread_.joinable()) return;
    running_.store(false);
    sem_post(&wake_);
    thread_.join();
  }
  /// Control thread, after its commits: wake the publisher (async-signal-safe, no allocation).
  void notify() noexcept { sem_post(&wake_); }

  /// Messages overwritten before they were published, over every channel.
  unsigned long overwritten() const noexcept {
    unsigned long n = 0;
    for (const auto& c : channels_) n += c->overwritten();
    return n;
  }

 private:
  struct ChannelBase {
    virtual ~ChannelBase() = default;
    virtual void drain() = 0;
    virtual unsigned long overwritten() const noexcept = 0;
  };
  template <class Msg>
  struct Channel final : ChannelBase {
    Channel(const Msg& prototype, std::function<void(const Msg&)> p) : slot(prototype), publish(std::move(p)) {}
    void drain() override {
      if (const Msg* m = slot.take()) publish(*m);
    }
    unsigned long overwritten() const noexcept override { return slot.overwritten(); }
    LatestMessage<Msg> slot;
    std::function<void(const Msg&)> publish;
  };

  void run() {
    // Normal priority even when the node's threads run SCHED_FIFO (~realtime_priority):
    // a thread inherits its creator's policy.
    sched_param normal{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
    while (true) {
      timespec until{};
      clock_gettime(CLOCK_REALTIME, &until);
      until.tv_nsec += 100'000'000;  // wake at least every 0.1 s to see stop()
      if (until.tv_nsec >= 1'000'000'000) {
        until.tv_nsec -= 1'000'000'000;
        ++until.tv_sec;
      }
      while (sem_timedwait(&wake_, &until) != 0 && errno == EINTR) {
      }
      while (sem_trywait(&wake_) == 0) {  // one pass for every wake-up already posted
      }
      const bool last = !running_.load();  // read before draining: after stop(), this pass sees every commit
      for (const auto& c : channels_) c->drain();
      if (last) return;
    }
  }

  std::vector<std::unique_ptr<ChannelBase>> channels_;
  sem_t wake_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace omniwbc::ros_adapter

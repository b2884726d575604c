#include "autonomy/nn/parallel.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace mite::nn {
namespace {

// Waits until `ready()` holds: first by spinning briefly (a training step issues hundreds of
// short parallel loops, and a sleeping thread takes tens of microseconds to wake), then by
// yielding, then, after about a millisecond, by blocking on `cv` under `mutex`.
template <typename Ready>
void await(std::mutex& mutex, std::condition_variable& cv, Ready ready) {
  for (int i = 0; i < 2000; ++i) {
    if (ready()) return;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(1);
  while (std::chrono::steady_clock::now() < give_up) {
    if (ready()) return;
    std::this_thread::yield();
  }
  std::unique_lock lock(mutex);
  cv.wait(lock, ready);
}

class Pool {
 public:
  ~Pool() { resize(1); }

  void resize(int threads) {
    if (threads < 1) throw std::invalid_argument("thread count must be at least 1");
    {
      std::unique_lock lock(mutex_);
      stopping_ = true;
      generation_.fetch_add(1);
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
    workers_.clear();
    stopping_ = false;
    threads_ = threads;
    // A new worker must start from the generation current now: reading it later, after the
    // first run() has already advanced it, would make the worker miss that run forever.
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this, start = generation_.load()] { work(start); });
  }

  int threads() const { return threads_; }

  void run(std::int64_t count, const std::function<void(std::int64_t)>& body) {
    if (threads_ == 1 || count <= 1 || running_) {
      for (std::int64_t i = 0; i < count; ++i) body(i);
      return;
    }
    {
      std::unique_lock lock(mutex_);
      body_ = &body;
      count_ = count;
      next_.store(0);
      active_.store(static_cast<int>(workers_.size()));
      error_ = nullptr;
      running_ = true;
      generation_.fetch_add(1);  // publishes the fields above to spinning workers
    }
    wake_.notify_all();
    drain();
    await(mutex_, done_, [this] { return active_.load() == 0; });
    running_ = false;
    body_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void drain() {
    for (std::int64_t i = next_.fetch_add(1); i < count_; i = next_.fetch_add(1)) {
      try {
        (*body_)(i);
      } catch (...) {
        std::unique_lock lock(mutex_);
        if (!error_) error_ = std::current_exception();
      }
    }
  }

  void work(std::uint64_t seen) {
    while (true) {
      await(mutex_, wake_, [&] { return generation_.load() != seen; });
      seen = generation_.load();
      {
        std::unique_lock lock(mutex_);  // stopping_ is written under the lock
        if (stopping_) return;
      }
      drain();
      if (active_.fetch_sub(1) == 1) {
        // Under the lock, so a run() that has just found active_ non-zero and is about to block
        // cannot miss this notification.
        std::unique_lock lock(mutex_);
        done_.notify_all();
      }
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(std::int64_t)>* body_ = nullptr;
  std::int64_t count_ = 0;
  std::atomic<std::int64_t> next_{0};
  std::atomic<int> active_{0};
  int threads_ = 1;
  std::atomic<bool> running_{false};
  bool stopping_ = false;
  std::atomic<std::uint64_t> generation_{0};
  std::exception_ptr error_;
};

Pool& pool() {
  static Pool instance;
  return instance;
}

}  // namespace

void set_thread_count(int threads) { pool().resize(threads); }
int thread_count() { return pool().threads(); }
void parallel_for(std::int64_t count, const std::function<void(std::int64_t)>& body) { pool().run(count, body); }

}  // namespace mite::nn

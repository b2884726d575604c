#include "autonomy/nn/parallel.hpp"

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace mite::nn {
namespace {

class Pool {
 public:
  ~Pool() { resize(1); }

  void resize(int threads) {
    if (threads < 1) throw std::invalid_argument("thread count must be at least 1");
    {
      std::unique_lock lock(mutex_);
      stopping_ = true;
      ++generation_;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
    workers_.clear();
    stopping_ = false;
    threads_ = threads;
    // A new worker must start from the generation current now: reading it later, after the
    // first run() has already advanced it, would make the worker miss that run forever.
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this, start = generation_] { work(start); });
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
      active_ = static_cast<int>(workers_.size());
      error_ = nullptr;
      running_ = true;
      ++generation_;
    }
    wake_.notify_all();
    drain();
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return active_ == 0; });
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
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return generation_ != seen; });
        seen = generation_;
        if (stopping_) return;
      }
      drain();
      {
        std::unique_lock lock(mutex_);
        --active_;
      }
      done_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(std::int64_t)>* body_ = nullptr;
  std::int64_t count_ = 0;
  std::atomic<std::int64_t> next_{0};
  int active_ = 0;
  int threads_ = 1;
  std::atomic<bool> running_{false};
  bool stopping_ = false;
  std::uint64_t generation_ = 0;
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

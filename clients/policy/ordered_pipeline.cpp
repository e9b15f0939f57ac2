#include "clients/policy/ordered_pipeline.h"

#include <atomic>
#include <exception>
#include <future>
#include <stdexcept>
#include <thread>
#include <vector>

namespace uvd::policy {

void run_ordered_pipeline(int n, int threads, const std::function<void(int)>& work,
                          const std::function<void(int)>& then) {
  if (threads < 0) throw std::invalid_argument("threads: must be >= 0");
  if (threads == 0) {
    for (int k = 0; k < n; ++k) {
      work(k);
      then(k);
    }
    return;
  }
  std::vector<std::promise<void>> done(static_cast<std::size_t>(n));
  std::vector<std::future<void>> ready;
  ready.reserve(done.size());
  for (std::promise<void>& p : done) ready.push_back(p.get_future());
  std::atomic<int> next{0};
  const auto worker = [&] {
    for (int k = next++; k < n; k = next++) {
      try {
        work(k);
        done[static_cast<std::size_t>(k)].set_value();
      } catch (...) {
        done[static_cast<std::size_t>(k)].set_exception(std::current_exception());
      }
    }
  };
  std::vector<std::thread> pool;
  struct Join {
    std::vector<std::thread>& pool;
    ~Join() {
      for (std::thread& t : pool) t.join();
    }
  } join{pool};
  for (int t = 0; t < threads && t < n; ++t) pool.emplace_back(worker);
  for (int k = 0; k < n; ++k) {
    ready[static_cast<std::size_t>(k)].get();
    then(k);
  }
}

}  // namespace uvd::policy

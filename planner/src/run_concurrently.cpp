#include "run_concurrently.h"

#include <exception>
#include <thread>
#include <vector>

namespace ezlift::planner {

void runConcurrently(std::size_t count, const std::function<void(std::size_t)>& task, std::atomic<bool>& stop) {
  std::vector<std::exception_ptr> errors(count);
  const auto guarded = [&](std::size_t i) {
    try {
      task(i);
    } catch (...) {
      errors[i] = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(count);
  std::exception_ptr start_error;
  for (std::size_t i = 1; i < count; ++i) {
    try {
      threads.emplace_back(guarded, i);
    } catch (...) {
      start_error = std::current_exception();
      stop = true;
      break;
    }
  }
  if (!start_error && count > 0) guarded(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  if (start_error) std::rethrow_exception(start_error);
}

}  // namespace ezlift::planner

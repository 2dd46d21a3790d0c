#include "run_concurrently.h"

#include <exception>
#include <optional>
#include <system_error>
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
  std::optional<ThreadStartError> start_error;
  for (std::size_t i = 1; i < count; ++i) {
    try {
      threads.emplace_back(guarded, i);
    } catch (const std::system_error& e) {
      start_error.emplace(i, e.what());
      stop = true;
      break;
    }
  }
  if (!start_error && count > 0) guarded(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  if (start_error) throw *start_error;
}

}  // namespace ezlift::planner

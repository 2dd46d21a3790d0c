#pragma once
/// \file run_concurrently.h
/// Private to ezlift::planner (not installed): running a fixed number of tasks at once, with no
/// thread outliving the call and no exception lost (planPath's portfolio, plan.h).

#include <atomic>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace ezlift::planner {

/// runConcurrently could not start thread `index` (1 ≤ index < count); what() says why.
struct ThreadStartError : std::runtime_error {
  ThreadStartError(std::size_t thread_index, const std::string& why) : std::runtime_error(why), index(thread_index) {}
  std::size_t index;
};

/// Runs task(0) on the calling thread and task(1), ..., task(count − 1) on count − 1 new threads,
/// and returns when every one has returned. When a task throws, `stop` is set (tasks are expected
/// to poll it and end early) and, after every thread has been joined, the exception of the
/// lowest-numbered task that threw is rethrown; the others' are dropped. A thread that cannot be
/// started (the system's thread or memory limit) sets `stop` too, task(0) is then not run, and
/// after joining those started ThreadStartError is thrown (unless a started task threw). `task`
/// is called concurrently from several threads: it must be safe for that.
void runConcurrently(std::size_t count, const std::function<void(std::size_t)>& task, std::atomic<bool>& stop);

}  // namespace ezlift::planner

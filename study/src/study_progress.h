#pragma once
// Private to ezlift::study: the Monte Carlo study's progress line on stderr (done/total, ETA,
// success rate at the largest budget). Thread-safe.

#include <chrono>
#include <cmath>
#include <iomanip>
#include <mutex>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>

#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/monte_carlo_trial.h"

namespace ezlift::study::detail {

class Progress {
 public:
  Progress(const StudyOptions& o, std::size_t total, std::size_t done, std::string max_key)
      : out_(o.progress), terminal_(o.progress_is_terminal), interval_(o.progress_interval_s), total_(total),
        done_at_start_(done), done_(done), max_key_(std::move(max_key)), start_(Clock::now()), last_(start_) {}

  void trialDone(const TrialRecord& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    bool solved_somewhere = false;  // feasibility any_solved: a trial can decide it
    for (const auto& b : r.budgets) solved_somewhere = solved_somewhere || b.second.solved;
    if (r.feasible || solved_somewhere) {
      ++feasible_;
      for (const auto& [key, o] : r.budgets) {
        if (key == max_key_ && o.solved) ++solved_;
      }
    }
    print(false);
  }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    print(true);
    if (out_ && terminal_) *out_ << "\n" << std::flush;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void print(bool final_line) {
    if (!out_) return;
    const auto now = Clock::now();
    if (!terminal_ && !final_line && std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::size_t ran = done_ - done_at_start_;
    std::ostringstream line;
    line << "ezlift montecarlo: " << done_ << "/" << total_ << " trials";
    if (ran > 0 && done_ < total_) {
      const double eta = elapsed / static_cast<double>(ran) * static_cast<double>(total_ - done_);
      line << ", ETA " << formatDuration(eta);
    }
    line << ", elapsed " << formatDuration(elapsed);
    if (feasible_ > 0) {
      line << ", success@" << max_key_ << " " << std::fixed << std::setprecision(1)
           << 100.0 * static_cast<double>(solved_) / static_cast<double>(feasible_) << "% of " << feasible_ << " feasible";
    }
    if (terminal_) {
      *out_ << "\r" << line.str() << "\033[K" << std::flush;
    } else {
      *out_ << line.str() << "\n" << std::flush;
    }
  }
  static std::string formatDuration(double s) {
    std::ostringstream o;
    const long t = std::lround(s);
    if (t >= 3600) o << t / 3600 << "h" << std::setw(2) << std::setfill('0') << (t % 3600) / 60 << "m";
    else if (t >= 60) o << t / 60 << "m" << std::setw(2) << std::setfill('0') << t % 60 << "s";
    else o << std::fixed << std::setprecision(1) << s << "s";
    return o.str();
  }

  std::ostream* out_;
  bool terminal_;
  double interval_;
  std::size_t total_, done_at_start_, done_;
  std::size_t feasible_ = 0, solved_ = 0;
  std::string max_key_;
  Clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace ezlift::study::detail

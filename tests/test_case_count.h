#pragma once
/// \file test_case_count.h
/// How many random cases an oracle test runs.
///
/// The plain (Release) build runs every oracle test at its full count: that is where their
/// statistical reach comes from, and CI runs it first. Under the sanitizers (EZLIFT_SANITIZED)
/// code runs 2–10× slower and the point is different: memory errors, undefined behaviour and
/// data races, which show up on the code paths the first cases already take (every category of
/// a test's adversarial cases is still visited). There a test runs a tenth of its cases, so the
/// sanitizer stages stay inside CI's time budget.

namespace ezlift::test {

#ifdef EZLIFT_SANITIZED
inline constexpr int kSanitizerCaseDivisor = 10;
#else
inline constexpr int kSanitizerCaseDivisor = 1;
#endif

/// `full` in the plain build; full / 10 (at least 1) under the sanitizers.
constexpr int caseCount(int full) {
  return full / kSanitizerCaseDivisor > 0 ? full / kSanitizerCaseDivisor : 1;
}

}  // namespace ezlift::test

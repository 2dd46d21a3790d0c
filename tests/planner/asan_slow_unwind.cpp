// ASan default options of test_plan (the environment's ASAN_OPTIONS take precedence).
// test_plan runs every planner, SORRT* among them, whose OMPL 1.5.2 sampler leaks (see
// tools/sanitizers/lsan.supp). Matching that suppression needs the allocation stack through
// OMPL, which has no frame pointers: so this binary unwinds malloc stacks the slow (DWARF) way.
// Everything else keeps ASan's fast unwinder, which is 2–6× cheaper on allocation-heavy code.
#if defined(__SANITIZE_ADDRESS__)
#define EZLIFT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define EZLIFT_ASAN 1
#endif
#endif

#if defined(EZLIFT_ASAN)
extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0"; }
#endif

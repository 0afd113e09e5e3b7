// A deliberate data race. Built with -fsanitize=thread, it must make TSan print
// "WARNING: ThreadSanitizer: data race"; the CTest entry RtTsan.DetectsDeliberateRace checks that,
// so a silently broken TSan cannot make test_rt_tsan pass vacuously.
#include <cstdio>
#include <thread>

namespace {
int g_counter = 0;  // deliberately not atomic
}

int main() {
  std::thread a([] {
    for (int i = 0; i < 10000; ++i) {
      ++g_counter;
    }
  });
  std::thread b([] {
    for (int i = 0; i < 10000; ++i) {
      ++g_counter;
    }
  });
  a.join();
  b.join();
  std::printf("counter = %d\n", g_counter);
  return 0;
}

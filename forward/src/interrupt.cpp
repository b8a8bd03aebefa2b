// The interrupt hook. See brvean/interrupt.h.
#include "brvean/interrupt.h"

#include <atomic>

namespace brvean {
namespace {
std::atomic<InterruptHook> g_hook{nullptr};
}  // namespace

void SetInterruptHook(InterruptHook hook) { g_hook.store(hook); }

bool InterruptRequested() {
  const InterruptHook hook = g_hook.load(std::memory_order_relaxed);
  return hook && hook();
}

void PollInterrupt() {
  if (InterruptRequested()) throw Interrupted();
}

}  // namespace brvean

// Counts every heap allocation of the process while a guard is armed, including Eigen's (which calls
// malloc directly, not operator new).
//  * Plain builds: the executable defines the malloc family, forwarding to glibc's __libc_* entry
//    points; symbol interposition routes libstdc++'s operator new and every shared library's malloc here.
//  * AddressSanitizer and ThreadSanitizer builds: the sanitizer owns malloc (our definitions would bypass
//    it: the TSan test executables crashed at start), so we count through its documented allocation hook.
#include "alloc_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>

namespace {
std::atomic<int> g_armed{0};
std::atomic<std::size_t> g_count{0};
inline void noteAllocation() {
  if (g_armed.load(std::memory_order_relaxed) > 0) g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void onMalloc(const volatile void*, std::size_t) { noteAllocation(); }
void onFree(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(&onMalloc, &onFree);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  noteAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  noteAllocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  noteAllocation();
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t align, std::size_t size) {
  noteAllocation();
  return __libc_memalign(align, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  noteAllocation();
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  noteAllocation();
  void* p = __libc_memalign(align, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#endif

namespace perceptive::test {
std::size_t allocationsWhileArmed() { return g_count.load(); }
AllocationCounter::AllocationCounter() : start_(g_count.load()) { g_armed.fetch_add(1); }
AllocationCounter::~AllocationCounter() { g_armed.fetch_sub(1); }
std::size_t AllocationCounter::count() const { return g_count.load() - start_; }
}  // namespace perceptive::test

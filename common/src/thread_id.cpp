// A thread's id from memory instead of a system call, for Fast DDS.
//
// Debian builds Fast DDS 2.9.1 with its assertions compiled in. Its WriterProxy asserts,
// in every method that a received sample or heartbeat passes through, that the calling
// thread holds its mutex, and asks the kernel for the thread's id each time:
// `syscall(SYS_gettid)`, about six times per received sample. Where a system call is
// expensive (0.9 µs in a paravirtualised guest), that was about a fifth of a lockstep
// step's CPU. A thread's id never changes, so this definition of `syscall`, which the
// executables linking cosim_dds export in place of the C library's, answers SYS_gettid
// from a per-thread copy and passes every other call on unchanged. A forked child forgets
// the copy of the thread that forked it (its id is new).
#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>

namespace {

using SyscallFunction = long (*)(long, ...);

thread_local long this_thread_id = 0;

// Not a function-local static: its guard may wait through syscall(SYS_futex), i.e. here.
std::atomic<SyscallFunction> libc_function{nullptr};

SyscallFunction libc_syscall() {
  SyscallFunction function = libc_function.load(std::memory_order_acquire);
  if (function == nullptr) {
    function = reinterpret_cast<SyscallFunction>(dlsym(RTLD_NEXT, "syscall"));
    libc_function.store(function, std::memory_order_release);
  }
  return function;
}

void forget_thread_id_in_child() { this_thread_id = 0; }

[[gnu::constructor]] void prepare_thread_ids() {
  libc_syscall();
  pthread_atfork(nullptr, nullptr, forget_thread_id_in_child);
}

}  // namespace

namespace cosim {
void use_cached_thread_ids() {}
}  // namespace cosim

extern "C" long syscall(long number, ...) noexcept {
  if (number == SYS_gettid) {
    if (this_thread_id == 0) this_thread_id = libc_syscall()(SYS_gettid);
    return this_thread_id;
  }
  // As the C library's own does: six arguments, whatever the call uses.
  va_list arguments;
  va_start(arguments, number);
  long a[6];
  for (long& argument : a) argument = va_arg(arguments, long);
  va_end(arguments);
  return libc_syscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

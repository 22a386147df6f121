// thread_id.cpp: the processes' own `syscall` answers SYS_gettid from a per-thread copy
// (Debian's Fast DDS asks for it about six times per received sample) and passes every
// other call to the C library's.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <thread>

#include "cosim/dds.hpp"

namespace {

TEST(ThreadIds, FastDdsFindsTheProcessesOwnSyscallBeforeTheCLibrarys) {
  cosim::use_cached_thread_ids();
  // What a shared library's reference to `syscall` binds to: the first definition in the
  // global scope, which must be the executable's, not libc's.
  void* first = dlsym(RTLD_DEFAULT, "syscall");
  void* libc = dlsym(RTLD_NEXT, "syscall");
  ASSERT_NE(first, nullptr);
  ASSERT_NE(libc, nullptr);
  EXPECT_NE(first, libc);
  Dl_info where{};
  ASSERT_NE(dladdr(libc, &where), 0);
  EXPECT_NE(std::string(where.dli_fname).find("libc.so"), std::string::npos) << where.dli_fname;
  ASSERT_NE(dladdr(first, &where), 0);
  EXPECT_EQ(std::string(where.dli_fname).find("libc.so"), std::string::npos) << where.dli_fname;
}

TEST(ThreadIds, EachThreadGetsItsOwnIdEveryTime) {
  const long main_id = syscall(SYS_gettid);
  EXPECT_EQ(main_id, gettid());
  EXPECT_EQ(syscall(SYS_gettid), main_id);
  long other_id = 0;
  long other_kernel_id = -1;
  std::thread other([&] {
    other_id = syscall(SYS_gettid);
    other_kernel_id = gettid();
  });
  other.join();
  EXPECT_EQ(other_id, other_kernel_id);
  EXPECT_NE(other_id, main_id);
  EXPECT_EQ(syscall(SYS_gettid), main_id);
}

TEST(ThreadIds, AForkedChildDoesNotKeepItsParentsId) {
  const long parent_id = syscall(SYS_gettid);  // the copy is made
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const long id = syscall(SYS_gettid);
    _exit(id == gettid() && id != parent_id ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(ThreadIds, OtherCallsPassThroughWithTheirArgumentsAndErrors) {
  EXPECT_EQ(syscall(SYS_getpid), getpid());
  errno = 0;
  EXPECT_EQ(syscall(SYS_close, -1), -1);
  EXPECT_EQ(errno, EBADF);
  int ends[2];
  ASSERT_EQ(syscall(SYS_pipe2, ends, 0), 0);
  const char text[] = "lockstep";
  EXPECT_EQ(syscall(SYS_write, ends[1], text, sizeof text), static_cast<long>(sizeof text));
  char back[sizeof text] = {};
  // pread64 on a pipe fails (ESPIPE) after taking all four arguments; read takes three.
  EXPECT_EQ(syscall(SYS_pread64, ends[0], back, sizeof back, 0L), -1);
  EXPECT_EQ(errno, ESPIPE);
  EXPECT_EQ(syscall(SYS_read, ends[0], back, sizeof back), static_cast<long>(sizeof back));
  EXPECT_STREQ(back, text);
  close(ends[0]);
  close(ends[1]);
}

}  // namespace

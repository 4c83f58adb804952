// A test-only LD_PRELOAD shim: a slower network stack for one process. In the process whose
// program name (argv[0]'s basename) is $SLOW_SEND_PROCESS, every sendmsg, sendto and sendmmsg first
// sleeps $SLOW_SEND_US microseconds (default 1000), then calls libc's. Other processes are left
// alone, so a launch can be started with it in LD_PRELOAD and only one node slows down.
// tests/deploy/loop_timing_test.sh uses it to show that its timing check fails on a slower stack
// (this kernel has no netem). Nothing in the production code knows of it.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

static int delay_us = -1;  // -1: not decided yet; 0: not this process

static void slow_down(void) {
  if (delay_us < 0) {
    const char* process = getenv("SLOW_SEND_PROCESS");
    const char* us = getenv("SLOW_SEND_US");
    delay_us = process != NULL && strcmp(process, program_invocation_short_name) == 0 ? (us ? atoi(us) : 1000) : 0;
  }
  if (delay_us <= 0) return;
  const int saved = errno;
  struct timespec t = {delay_us / 1000000, (long)(delay_us % 1000000) * 1000};
  while (nanosleep(&t, &t) != 0 && errno == EINTR) {
  }
  errno = saved;
}

ssize_t sendmsg(int fd, const struct msghdr* msg, int flags) {
  static ssize_t (*real)(int, const struct msghdr*, int);
  if (real == NULL) real = (ssize_t(*)(int, const struct msghdr*, int))dlsym(RTLD_NEXT, "sendmsg");
  slow_down();
  return real(fd, msg, flags);
}

ssize_t sendto(int fd, const void* buf, size_t len, int flags, const struct sockaddr* to, socklen_t tolen) {
  static ssize_t (*real)(int, const void*, size_t, int, const struct sockaddr*, socklen_t);
  if (real == NULL) real = (ssize_t(*)(int, const void*, size_t, int, const struct sockaddr*, socklen_t))dlsym(RTLD_NEXT, "sendto");
  slow_down();
  return real(fd, buf, len, flags, to, tolen);
}

int sendmmsg(int fd, struct mmsghdr* msgs, unsigned int n, int flags) {
  static int (*real)(int, struct mmsghdr*, unsigned int, int);
  if (real == NULL) real = (int (*)(int, struct mmsghdr*, unsigned int, int))dlsym(RTLD_NEXT, "sendmmsg");
  slow_down();
  return real(fd, msgs, n, flags);
}

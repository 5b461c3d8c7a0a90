// Test tool for scripts/shm-kill (docs/reliability.md, "Killed holding a shared-memory lock").
// LD_PRELOAD: once the file $DIE_HOLDING_FILE exists and holds this process's pid, the process
// kills itself (SIGKILL) right after it has locked a process-shared mutex that lies in a mapping
// whose path contains $DIE_HOLDING_MATCH (default: any), e.g. a Fast DDS shared-memory port
// (/dev/shm/fastrtps_port*). That is the instant a kill -9 lands in now and then by chance.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static int armed(void) {
  const char* f = getenv("DIE_HOLDING_FILE");
  if (!f) return 0;
  FILE* fp = fopen(f, "r");
  if (!fp) return 0;
  long pid = 0;
  int ok = fscanf(fp, "%ld", &pid) == 1 && pid == (long)getpid();
  fclose(fp);
  return ok;
}

// The file mapped at address a (from /proc/self/maps), or "" when none.
static void mapping_of(const void* a, char* out, size_t n) {
  out[0] = 0;
  FILE* fp = fopen("/proc/self/maps", "r");
  if (!fp) return;
  char line[512];
  while (fgets(line, sizeof line, fp)) {
    unsigned long lo, hi;
    if (sscanf(line, "%lx-%lx", &lo, &hi) != 2) continue;
    if ((unsigned long)a >= lo && (unsigned long)a < hi) {
      char* slash = strchr(line, '/');
      if (slash) {
        strncpy(out, slash, n - 1);
        out[n - 1] = 0;
        out[strcspn(out, "\n")] = 0;
      }
      break;
    }
  }
  fclose(fp);
}

static void die(pthread_mutex_t* m) {
  if (!(m->__data.__kind & 128)) return;  // PTHREAD_MUTEX_PSHARED_BIT
  if (!armed()) return;
  char where[256];
  mapping_of(m, where, sizeof where);
  const char* want = getenv("DIE_HOLDING_MATCH");
  if (want && !strstr(where, want)) return;
  if (write(2, where, strlen(where)) < 0) {
  }
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  char msg[128];
  int n = snprintf(msg, sizeof msg,
                   ": die_holding: pid %d killed itself holding a shared mutex at %ld.%09ld\n",
                   getpid(), (long)ts.tv_sec, ts.tv_nsec);
  if (write(2, msg, n) < 0) {
  }
  kill(getpid(), SIGKILL);
}

int pthread_mutex_timedlock(pthread_mutex_t* m, const struct timespec* t) {
  static int (*real)(pthread_mutex_t*, const struct timespec*);
  if (!real) real = dlsym(RTLD_NEXT, "pthread_mutex_timedlock");
  int r = real(m, t);
  if (r == 0) die(m);
  return r;
}

int pthread_mutex_lock(pthread_mutex_t* m) {
  static int (*real)(pthread_mutex_t*);
  if (!real) real = dlsym(RTLD_NEXT, "pthread_mutex_lock");
  int r = real(m);
  if (r == 0 && (m->__data.__kind & 128)) die(m);
  return r;
}

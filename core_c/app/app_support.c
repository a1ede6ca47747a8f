/*
 * app_support.c -- what the subcommands and the benchmarks share: exit
 * codes, error reports, argument parsing of the scene commands (run,
 * meanfield, check), output folders, folders of cases, and the signals
 * that stop a run or a sweep.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* flock */

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>

#include "app.h"

/* The signal that asked to stop (0: none); set by on_stop_signal only. */
static volatile sig_atomic_t stop_signal = 0;

static void on_stop_signal(int signo) { stop_signal = signo; }

void tdv_app_catch_stop(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
}

int tdv_app_stop_signal(void) { return (int)stop_signal; }

int tdv_app_exit_code(tdv_status s, int reading_input) {
  if (s == TDV_OK) return TDV_EXIT_OK;
  if (s == TDV_EPARSE) return TDV_EXIT_USAGE;
  if (reading_input && (s == TDV_EINVAL || s == TDV_EIO || s == TDV_EDEGEN || s == TDV_ERANGE))
    return TDV_EXIT_USAGE;
  return TDV_EXIT_FAILED;
}

void tdv_app_report(const char *cmd, tdv_status s, const tdv_err *err) {
  if (err && err->msg[0])
    fprintf(stderr, "tdv %s: %s\n", cmd, err->msg);
  else
    fprintf(stderr, "tdv %s: %s\n", cmd, tdv_strerror(s));
}

int tdv_app_parse_args(int argc, char **argv, int from_run_allowed, tdv_app_args *a) {
  const char *cmd = argv[0];
  int i;
  memset(a, 0, sizeof *a);
  for (i = 1; i < argc; i++) {
    const char *arg = argv[i];
    if (!strcmp(arg, "--out") || !strcmp(arg, "--set") || !strcmp(arg, "--from-run")) {
      if (i + 1 >= argc) {
        char what[64];
        snprintf(what, sizeof what, "%s needs a value", arg);
        return tdv_app_usage(cmd, what);
      }
      if (!strcmp(arg, "--out")) {
        a->out = argv[++i];
        if (strlen(a->out) > TDV_APP_OUT_CHARS) {
          char what[96];
          snprintf(what, sizeof what, "--out: a folder name of %zu characters; at most %d",
                   strlen(a->out), TDV_APP_OUT_CHARS);
          return tdv_app_usage(cmd, what);
        }
      } else if (!strcmp(arg, "--set")) {
        if (a->nsets == TDV_APP_MAX_SETS) return tdv_app_usage(cmd, "too many --set options");
        a->sets[a->nsets++] = argv[++i];
      } else {
        if (!from_run_allowed) return tdv_app_usage(cmd, "--from-run is not an option here");
        a->from_run = argv[++i];
      }
    } else if (arg[0] == '-' && arg[1] == '-') {
      char what[128];
      snprintf(what, sizeof what, "unknown option '%s'", arg);
      return tdv_app_usage(cmd, what);
    } else if (!a->scene) {
      a->scene = arg;
    } else {
      char what[128];
      snprintf(what, sizeof what, "unexpected argument '%s'", arg);
      return tdv_app_usage(cmd, what);
    }
  }
  if (!a->scene) return tdv_app_usage(cmd, "missing SCENE");
  return 0;
}

int tdv_app_default_out(const char *scene, char *buf, size_t cap) {
  const char *base = strrchr(scene, '/');
  size_t len;
  int n;
  base = base ? base + 1 : scene;
  len = strlen(base);
  if (len > 4 && !strcmp(base + len - 4, ".ini")) len -= 4;
  n = snprintf(buf, cap, "runs/%.*s", (int)len, base);
  return n > 0 && (size_t)n < cap && n <= TDV_APP_OUT_CHARS ? 0 : -1;
}

tdv_status tdv_app_mkdir(const char *path, tdv_err *err) {
  char tmp[1024];
  size_t i, len = strlen(path);
  if (len == 0 || len >= sizeof tmp) {
    if (err) snprintf(err->msg, sizeof err->msg, "output folder name '%.200s' is empty or too long", path);
    return TDV_EIO;
  }
  memcpy(tmp, path, len + 1);
  for (i = 1; i <= len; i++) {
    if (tmp[i] != '/' && tmp[i] != '\0') continue;
    tmp[i] = '\0';
    if (mkdir(tmp, 0777) != 0 && errno != EEXIST) {
      if (err) snprintf(err->msg, sizeof err->msg, "cannot create folder '%.200s': %s", tmp, strerror(errno));
      return TDV_EIO;
    }
    tmp[i] = path[i];
  }
  return TDV_OK;
}

tdv_status tdv_app_claim_out(const char *dir, tdv_err *err) {
  char path[TDV_APP_OUT_CHARS + 16];
  tdv_status s;
  int fd;
  if (strlen(dir) > TDV_APP_OUT_CHARS) {
    snprintf(err->msg, sizeof err->msg, "output folder name of %zu characters; at most %d",
             strlen(dir), TDV_APP_OUT_CHARS);
    return TDV_EPARSE;
  }
  if ((s = tdv_app_mkdir(dir, err)) != TDV_OK) return s;
  snprintf(path, sizeof path, "%s/.lock", dir);
  /* Close-on-exec: the processes a sweep starts take their own locks. */
  fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    snprintf(err->msg, sizeof err->msg, "cannot create %.180s: %s", path, strerror(errno));
    return TDV_EIO;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    close(fd);
    if (e == EWOULDBLOCK)
      snprintf(err->msg, sizeof err->msg,
               "output folder %.180s is in use by another run (its .lock is held)", dir);
    else
      snprintf(err->msg, sizeof err->msg, "cannot lock %.180s: %s", path, strerror(e));
    return e == EWOULDBLOCK ? TDV_EPARSE : TDV_EIO;
  }
  return TDV_OK; /* fd stays open: the lock is held until the process exits */
}

int tdv_app_is_dir(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

int tdv_app_is_file(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

int tdv_app_join(char *buf, const char *dir, const char *name) {
  int n = snprintf(buf, TDV_APP_PATH_CHARS, "%s/%s", dir, name);
  return n > 0 && n < TDV_APP_PATH_CHARS;
}

static int name_cmp(const void *x, const void *y) {
  return strcmp(*(char *const *)x, *(char *const *)y);
}

void tdv_app_free_names(char **names, int n) {
  if (!names) return;
  for (int i = 0; i < n; i++) free(names[i]);
  free(names);
}

int tdv_app_list_dirs(const char *dir, char ***names) {
  DIR *d = opendir(dir);
  struct dirent *ent;
  char path[TDV_APP_PATH_CHARS];
  int n = 0, cap = 0, ok = d != NULL;
  *names = NULL;
  while (ok && (ent = readdir(d)) != NULL) {
    if (ent->d_name[0] == '.' || !tdv_app_join(path, dir, ent->d_name) || !tdv_app_is_dir(path))
      continue;
    if (n == cap) {
      char **grown = realloc(*names, (size_t)(cap ? 2 * cap : 16) * sizeof **names);
      ok = grown != NULL;
      if (!ok) break;
      *names = grown;
      cap = cap ? 2 * cap : 16;
    }
    ok = ((*names)[n] = malloc(strlen(ent->d_name) + 1)) != NULL;
    if (ok) strcpy((*names)[n++], ent->d_name);
  }
  if (d) closedir(d);
  if (!ok) {
    tdv_app_free_names(*names, n);
    *names = NULL;
    return -1;
  }
  if (n > 0) qsort(*names, (size_t)n, sizeof **names, name_cmp); /* NULL for n = 0 */
  return n;
}

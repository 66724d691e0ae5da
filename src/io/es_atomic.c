#include "es_atomic.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- removal on signals ------------------------------------------------------
 * A fixed table, so that the handler only reads memory and calls unlink and
 * raise (async-signal-safe). */
#define SLOTS 16
static char slot_path[SLOTS][ES_ATOMIC_PATH];
static volatile sig_atomic_t slot_used[SLOTS];
static const int caught[] = {SIGINT, SIGTERM, SIGHUP};

static void on_signal(int sig) {
  for (int i = 0; i < SLOTS; i++)
    if (slot_used[i]) unlink(slot_path[i]);
  signal(sig, SIG_DFL);
  raise(sig);
}

static void install_handlers(void) {
  static int done = 0;
  if (done) return;
  done = 1;
  for (size_t i = 0; i < sizeof caught / sizeof caught[0]; i++) {
    struct sigaction old;
    if (sigaction(caught[i], NULL, &old) != 0 || old.sa_handler != SIG_DFL) continue; /* nohup */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(caught[i], &sa, NULL);
  }
}

static void slot_add(const char *path) {
  install_handlers();
  for (int i = 0; i < SLOTS; i++)
    if (!slot_used[i]) {
      snprintf(slot_path[i], ES_ATOMIC_PATH, "%s", path);
      slot_used[i] = 1;
      return;
    }
}

static void slot_remove(const char *path) {
  for (int i = 0; i < SLOTS; i++)
    if (slot_used[i] && !strcmp(slot_path[i], path)) slot_used[i] = 0;
}

/* ---- the files read and the outputs being written -------------------------------
 * Device and inode of each input (es_atomic_input, once tracking is on) and
 * of each existing target being replaced (es_atomic_begin, until commit or
 * abort): an output may not be an input, whichever is opened first. Sweeps
 * open files from several threads: the tables are guarded. */
typedef struct {
  dev_t dev;
  ino_t ino;
  long serial;        /* outputs: the es_atomic's serial */
  char option[64];    /* outputs: the option naming it */
  char *path;         /* as given, for messages */
  char *read_as;      /* outputs: the path it was asked for as an input, NULL if not */
} file_id;
static file_id *ids_in, *ids_out;
static size_t n_in, cap_in, n_out, cap_out;
static long next_serial;
static int tracking; /* inputs are remembered (es_atomic_track_inputs) */
static pthread_mutex_t ids_lock = PTHREAD_MUTEX_INITIALIZER;

void es_atomic_track_inputs(void) {
  pthread_mutex_lock(&ids_lock);
  tracking = 1;
  pthread_mutex_unlock(&ids_lock);
}

static int remember(file_id **tab, size_t *n, size_t *cap, const struct stat *sb,
                    const char *path, long serial, const char *option) {
  if (*n == *cap) {
    size_t nc = *cap ? 2 * *cap : 16;
    file_id *nt = realloc(*tab, nc * sizeof *nt);
    if (!nt) return 0;
    *tab = nt;
    *cap = nc;
  }
  file_id *e = &(*tab)[*n];
  e->path = malloc(strlen(path) + 1);
  if (!e->path) return 0;
  strcpy(e->path, path);
  e->dev = sb->st_dev;
  e->ino = sb->st_ino;
  e->serial = serial;
  e->read_as = NULL;
  snprintf(e->option, sizeof e->option, "%s", option ? option : "");
  (*n)++;
  return 1;
}

static file_id *find_id(file_id *tab, size_t n, const struct stat *sb) {
  for (size_t i = 0; i < n; i++)
    if (tab[i].dev == sb->st_dev && tab[i].ino == sb->st_ino) return &tab[i];
  return NULL;
}

static void forget_output(long serial) {
  for (size_t i = 0; i < n_out; i++)
    if (ids_out[i].serial == serial) {
      free(ids_out[i].path);
      free(ids_out[i].read_as);
      ids_out[i] = ids_out[--n_out];
      return;
    }
}

static es_status destroys_input(es_err *err, const char *opt, const char *out, const char *in) {
  return es_err_set(err, ES_EINVAL, "es_atomic_begin",
                    "%s: '%s' is the input file '%s': writing it would destroy the input", opt,
                    out, in);
}

static const char *kind_of(mode_t m) {
  return S_ISFIFO(m) ? "a FIFO or pipe" : S_ISCHR(m) ? "a character device"
       : S_ISBLK(m) ? "a block device" : S_ISSOCK(m) ? "a socket" : "not a plain file";
}

es_status es_atomic_input(const char *path, const char *what, long long max_bytes,
                          unsigned flags, FILE **f, es_err *err) {
  const char *fn = "es_atomic_input";
  if (f) *f = NULL;
  if (!what) what = "input";
  if (!path || !*path) return es_err_set(err, ES_EINVAL, fn, "%s: no file given", what);
  struct stat sb;
  if (stat(path, &sb) != 0)
    return es_err_set(err, ES_EINVAL, fn, "%s: cannot read '%s': %s", what, path,
                      strerror(errno));
  if (S_ISDIR(sb.st_mode))
    return es_err_set(err, ES_EINVAL, fn, "%s: '%s' is a directory, not a file", what, path);
  /* a FIFO would block the open (and the read) forever, /dev/zero never ends */
  if (!S_ISREG(sb.st_mode))
    return es_err_set(err, ES_EINVAL, fn, "%s: '%s' is not a regular file (%s); give a "
                      "regular file", what, path, kind_of(sb.st_mode));
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0)
    return es_err_set(err, ES_EINVAL, fn, "%s: cannot read '%s': %s", what, path,
                      strerror(errno));
  es_status s = ES_OK;
  if (fstat(fd, &sb) != 0)
    s = es_err_set(err, ES_EFAIL, fn, "%s: '%s': %s", what, path, strerror(errno));
  else if (!S_ISREG(sb.st_mode)) /* replaced between stat and open */
    s = es_err_set(err, ES_EINVAL, fn, "%s: '%s' is not a regular file (%s); give a "
                   "regular file", what, path, kind_of(sb.st_mode));
  else if (max_bytes > 0 && (long long)sb.st_size > max_bytes)
    s = es_err_set(err, ES_EINVAL, fn, "%s: '%s' has %lld bytes, more than the %lld such a "
                   "file may have", what, path, (long long)sb.st_size, max_bytes);
  if (s == ES_OK) {
    pthread_mutex_lock(&ids_lock);
    file_id *o = find_id(ids_out, n_out, &sb);
    if (o) {
      /* the reader may carry on (zcompare reports an unreadable record and
       * goes on): the commit is refused too */
      s = destroys_input(err, o->option, o->path, path);
      if (!o->read_as && (o->read_as = malloc(strlen(path) + 1))) strcpy(o->read_as, path);
    } else if (tracking && !(flags & ES_ATOMIC_OWN) && !find_id(ids_in, n_in, &sb) &&
               !remember(&ids_in, &n_in, &cap_in, &sb, path, 0, NULL)) {
      s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
    }
    pthread_mutex_unlock(&ids_lock);
  }
  /* reads block again (a regular file never waits, but stdio expects it) */
  int fl = s == ES_OK ? fcntl(fd, F_GETFL) : -1;
  if (s == ES_OK && (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0))
    s = es_err_set(err, ES_EFAIL, fn, "%s: '%s': %s", what, path, strerror(errno));
  if (s != ES_OK || !f) {
    close(fd);
    return s;
  }
  *f = fdopen(fd, "rb");
  if (!*f) {
    int e = errno;
    close(fd);
    return es_err_set(err, ES_EFAIL, fn, "%s: '%s': %s", what, path, strerror(e));
  }
  return ES_OK;
}

/* The first component of path longer than the file system allows (0 if none). */
static size_t long_component(const char *path, const char *dir, const char **at) {
  long max = pathconf(dir, _PC_NAME_MAX);
  if (max <= 0) max = NAME_MAX;
  for (const char *p = path; *p;) {
    size_t n = strcspn(p, "/");
    if (n > (size_t)max) {
      *at = p;
      return n;
    }
    p += n;
    p += strspn(p, "/");
  }
  return 0;
}

/* ---- the target ----------------------------------------------------------------- */
/* Follows symbolic links (also dangling ones) to the file that is replaced. */
static es_status resolve(const char *path, char *out, const char *opt, es_err *err) {
  const char *fn = "es_atomic_begin";
  if (strlen(path) >= ES_ATOMIC_PATH)
    return es_err_set(err, ES_EINVAL, fn, "%s: path too long", opt);
  char cur[ES_ATOMIC_PATH];
  snprintf(cur, sizeof cur, "%s", path);
  for (int hop = 0; hop < 40; hop++) {
    struct stat sb;
    if (lstat(cur, &sb) != 0 || !S_ISLNK(sb.st_mode)) {
      snprintf(out, ES_ATOMIC_PATH, "%s", cur);
      return ES_OK;
    }
    char link[ES_ATOMIC_PATH];
    ssize_t n = readlink(cur, link, sizeof link - 1);
    if (n < 0) return es_err_set(err, ES_EFAIL, fn, "%s: '%s': %s", opt, cur, strerror(errno));
    link[n] = '\0';
    char next[2 * ES_ATOMIC_PATH + 2];
    const char *slash = strrchr(cur, '/');
    if (link[0] == '/' || !slash) snprintf(next, sizeof next, "%s", link);
    else snprintf(next, sizeof next, "%.*s/%s", (int)(slash - cur), cur, link);
    if (strlen(next) >= sizeof cur)
      return es_err_set(err, ES_EINVAL, fn, "%s: '%s': link target path too long", opt, path);
    memcpy(cur, next, sizeof cur);
  }
  return es_err_set(err, ES_EINVAL, fn, "%s: '%s': too many levels of symbolic links", opt, path);
}

static void split(const char *target, char *dir, const char **base) {
  const char *slash = strrchr(target, '/');
  if (!slash) {
    strcpy(dir, ".");
    *base = target;
    return;
  }
  size_t n = (size_t)(slash - target);
  if (n == 0) n = 1; /* "/file" */
  memcpy(dir, target, n);
  dir[n] = '\0';
  *base = slash + 1;
}

#define PREFIX_BYTES 24

/* ".<prefix>.tmp.": the part of a temporary name that names its target. */
static void tmp_stem(const char *base, char *stem, size_t size) {
  snprintf(stem, size, ".%.*s.tmp.", PREFIX_BYTES, base);
}

/* Temporaries of writers of this target that died (killed with SIGKILL). */
static void remove_stale(const char *dir, const char *base) {
  char stem[PREFIX_BYTES + 8];
  tmp_stem(base, stem, sizeof stem);
  size_t ns = strlen(stem);
  DIR *dp = opendir(dir);
  if (!dp) return;
  struct dirent *e;
  while ((e = readdir(dp))) {
    if (strncmp(e->d_name, stem, ns)) continue;
    char *end;
    long pid = strtol(e->d_name + ns, &end, 10);
    if (*end != '.' || pid <= 0 || pid == (long)getpid()) continue;
    if (kill((pid_t)pid, 0) == 0 || errno == EPERM) continue; /* alive */
    char full[2 * ES_ATOMIC_PATH];
    snprintf(full, sizeof full, "%s/%s", dir, e->d_name);
    unlink(full);
  }
  closedir(dp);
}

es_status es_atomic_write_error(const es_atomic *a, int e, es_err *err) {
  return es_err_set(err, ES_EFAIL, "es_atomic_write", "%s: cannot write '%s': %s", a->option,
                    a->target, e ? strerror(e) : "write error");
}

es_status es_atomic_begin(es_atomic *a, const char *path, const char *option,
                          const char *const *inputs, es_err *err) {
  const char *fn = "es_atomic_begin";
  memset(a, 0, sizeof *a);
  snprintf(a->option, sizeof a->option, "%s", option ? option : "output");
  const char *opt = a->option;
  if (!path || !*path) return es_err_set(err, ES_EINVAL, fn, "%s: no file given", opt);
  es_status s = resolve(path, a->target, opt, err);
  if (s != ES_OK) return s;
  struct stat tb;
  int exists = stat(a->target, &tb) == 0;
  if (exists && S_ISDIR(tb.st_mode))
    return es_err_set(err, ES_EINVAL, fn, "%s: '%s' is a directory", opt, path);
  if (exists && !S_ISREG(tb.st_mode))
    return es_err_set(err, ES_EINVAL, fn,
                      "%s: '%s' is not a regular file (a device, FIFO or socket); "
                      "it is left as it is", opt, path);
  for (int i = 0; exists && inputs && inputs[i]; i++) {
    struct stat ib;
    if (inputs[i][0] && stat(inputs[i], &ib) == 0 && ib.st_dev == tb.st_dev &&
        ib.st_ino == tb.st_ino)
      return destroys_input(err, opt, path, inputs[i]);
  }
  char dir[ES_ATOMIC_PATH];
  const char *base;
  split(a->target, dir, &base);
  if (!*base) return es_err_set(err, ES_EINVAL, fn, "%s: '%s' names a directory", opt, path);
  /* rename would fail late (ENAMETOOLONG, a runtime failure): the name is bad input */
  const char *at = NULL;
  size_t nlong = long_component(path, dir, &at);
  if (!nlong) nlong = long_component(a->target, dir, &at);
  if (nlong)
    return es_err_set(err, ES_EINVAL, fn, "%s: the file name '%.24s...' has %zu bytes, more "
                      "than this file system allows in one name (NAME_MAX = %ld)", opt, at,
                      nlong, pathconf(dir, _PC_NAME_MAX) > 0 ? pathconf(dir, _PC_NAME_MAX)
                                                            : (long)NAME_MAX);
  if (exists) {
    s = ES_OK;
    pthread_mutex_lock(&ids_lock);
    const file_id *in = find_id(ids_in, n_in, &tb);
    if (in) s = destroys_input(err, opt, path, in->path);
    else if (!remember(&ids_out, &n_out, &cap_out, &tb, path, ++next_serial, opt))
      s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
    else a->serial = next_serial;
    pthread_mutex_unlock(&ids_lock);
    if (s != ES_OK) return s;
  }
  remove_stale(dir, base);
  char stem[PREFIX_BYTES + 8];
  tmp_stem(base, stem, sizeof stem);
  if (strlen(dir) + strlen(stem) + 32 >= sizeof a->tmp) {
    es_atomic_abort(a);
    return es_err_set(err, ES_EINVAL, fn, "%s: path too long", opt);
  }
  snprintf(a->tmp, sizeof a->tmp, "%s/%s%ld.XXXXXX", dir, stem, (long)getpid());
  int fd = mkstemp(a->tmp);
  if (fd < 0) {
    int e = errno;
    a->tmp[0] = '\0';
    es_atomic_abort(a); /* forgets the target */
    struct stat db;
    int dir_ok = stat(dir, &db) == 0 && S_ISDIR(db.st_mode);
    if ((e == ENOENT || e == ENOTDIR) && dir_ok) /* e.g. /proc */
      return es_err_set(err, ES_EINVAL, fn, "%s: cannot create '%s': the directory '%s' is "
                        "read-only or does not take new files (%s)", opt, path, dir, strerror(e));
    if (e == ENOENT || e == ENOTDIR)
      return es_err_set(err, ES_EINVAL, fn, "%s: cannot create '%s': the directory '%s' does "
                        "not exist", opt, path, dir);
    if (e == EROFS)
      return es_err_set(err, ES_EINVAL, fn, "%s: cannot create '%s': the directory '%s' is on a "
                        "read-only file system", opt, path, dir);
    if (e == ENAMETOOLONG)
      return es_err_set(err, ES_EINVAL, fn, "%s: cannot create '%s': %s (the limits are "
                        "PATH_MAX = %d bytes a path, NAME_MAX = %d a name)", opt, path,
                        strerror(e), PATH_MAX, NAME_MAX);
    if (e == EACCES || e == EPERM)
      return es_err_set(err, ES_EINVAL, fn, "%s: cannot create '%s': the directory '%s' is "
                        "read-only for this user (%s)", opt, path, dir, strerror(e));
    return es_err_set(err, ES_EFAIL, fn, "%s: cannot create '%s': %s", opt, path, strerror(e));
  }
  slot_add(a->tmp);
  /* mkstemp makes 0600; an output gets the usual 0666 less the umask */
  mode_t mask = umask(0);
  umask(mask);
  int ok = fchmod(fd, 0666 & ~mask) == 0;
  int e = errno;
  if (close(fd) != 0 && ok) {
    ok = 0;
    e = errno;
  }
  if (!ok) {
    es_atomic_write_error(a, e, err);
    es_atomic_abort(a);
    return ES_EFAIL;
  }
  return ES_OK;
}

es_status es_atomic_begin_stream(es_atomic *a, const char *path, const char *option,
                                 const char *const *inputs, FILE **out, es_err *err) {
  *out = NULL;
  es_status s = es_atomic_begin(a, path, option, inputs, err);
  if (s != ES_OK) return s;
  a->stream = fopen(a->tmp, "wb");
  if (!a->stream) {
    es_atomic_write_error(a, errno, err);
    es_atomic_abort(a);
    return ES_EFAIL;
  }
  *out = a->stream;
  return ES_OK;
}

es_status es_atomic_commit(es_atomic *a, es_err *err) {
  if (!a->tmp[0]) return es_err_set(err, ES_EFAIL, "es_atomic_commit", "nothing to commit");
  es_status rs = ES_OK;
  if (a->serial) {
    pthread_mutex_lock(&ids_lock);
    for (size_t i = 0; i < n_out; i++)
      if (ids_out[i].serial == a->serial && ids_out[i].read_as)
        rs = destroys_input(err, a->option, ids_out[i].path, ids_out[i].read_as);
    pthread_mutex_unlock(&ids_lock);
  }
  if (rs != ES_OK) {
    es_atomic_abort(a);
    return rs;
  }
  if (a->stream) {
    FILE *f = a->stream;
    a->stream = NULL;
    errno = 0;
    int bad = fflush(f) != 0 || ferror(f);
    int e = errno;
    if (fclose(f) != 0 && !bad) {
      bad = 1;
      e = errno;
    }
    if (bad) {
      es_atomic_write_error(a, e, err);
      es_atomic_abort(a);
      return ES_EFAIL;
    }
  }
  if (rename(a->tmp, a->target) != 0) {
    int e = errno;
    es_err_set(err, ES_EFAIL, "es_atomic_commit", "%s: cannot rename into '%s': %s", a->option,
               a->target, strerror(e));
    es_atomic_abort(a);
    return ES_EFAIL;
  }
  slot_remove(a->tmp);
  a->tmp[0] = '\0';
  es_atomic_abort(a); /* forgets the target */
  return ES_OK;
}

void es_atomic_abort(es_atomic *a) {
  if (!a) return;
  if (a->stream) fclose(a->stream);
  a->stream = NULL;
  if (a->tmp[0]) {
    unlink(a->tmp);
    slot_remove(a->tmp);
  }
  a->tmp[0] = '\0';
  if (a->serial) {
    pthread_mutex_lock(&ids_lock);
    forget_output(a->serial);
    pthread_mutex_unlock(&ids_lock);
    a->serial = 0;
  }
}

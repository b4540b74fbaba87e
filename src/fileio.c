/* fileio.c — bounded reads, atomic writes, output path checks. */
#define _POSIX_C_SOURCE 200809L
#include "fileio.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef NAME_MAX
#define NAME_MAX 255
#endif

/* ---- inputs ------------------------------------------------------------ */

static const char *file_kind(mode_t m)
{
    if (S_ISDIR(m))
        return "is a directory";
    if (S_ISFIFO(m))
        return "is a FIFO (named pipe)";
    if (S_ISCHR(m))
        return "is a character device";
    if (S_ISBLK(m))
        return "is a block device";
    if (S_ISSOCK(m))
        return "is a socket";
    return "is not a regular file";
}

/* open(2) that cannot block on a FIFO, then the type check on what was
 * opened (no race between a stat and the open). */
static int open_regular(const char *path, eva_diag *d)
{
    struct stat st;
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return eva_diag_set(d, path, 0, 0, "cannot open: %s", strerror(errno));
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return eva_diag_set(d, path, 0, 0, "cannot open: %s", strerror(e));
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return eva_diag_set(d, path, 0, 0, "%s; expected a regular file", file_kind(st.st_mode));
    }
    (void)fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    return fd;
}

int eva_input_check(const char *path, eva_diag *d)
{
    int fd = open_regular(path, d);
    if (fd < 0)
        return -1;
    close(fd);
    return 0;
}

FILE *eva_open_input(const char *path, eva_diag *d)
{
    int fd = open_regular(path, d);
    FILE *fp;
    if (fd < 0)
        return NULL;
    fp = fdopen(fd, "rb");
    if (!fp) {
        eva_diag_set(d, path, 0, 0, "cannot open: %s", strerror(errno));
        close(fd);
    }
    return fp;
}

char *eva_read_file(const char *path, eva_diag *d)
{
    FILE *fp = eva_open_input(path, d);
    char *buf;
    size_t n = 0, cap = 4096;
    if (!fp)
        return NULL;
    buf = malloc(cap);
    if (!buf) {
        fclose(fp);
        eva_diag_set(d, path, 0, 0, "out of memory");
        return NULL;
    }
    for (;;) {
        size_t got;
        if (n + 1 >= cap) {
            char *nb;
            if (cap > (size_t)EVA_FILE_MAX) {
                free(buf);
                fclose(fp);
                eva_diag_set(d, path, 0, 0, "file is larger than the limit of %ld bytes",
                             (long)EVA_FILE_MAX);
                return NULL;
            }
            cap *= 2;
            nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(fp);
                eva_diag_set(d, path, 0, 0, "out of memory");
                return NULL;
            }
            buf = nb;
        }
        got = fread(buf + n, 1, cap - 1 - n, fp);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(fp)) {
        eva_diag_set(d, path, 0, 0, "read error: %s", strerror(errno));
        free(buf);
        fclose(fp);
        return NULL;
    }
    fclose(fp);
    if (n > (size_t)EVA_FILE_MAX) {
        free(buf);
        eva_diag_set(d, path, 0, 0, "file is larger than the limit of %ld bytes",
                     (long)EVA_FILE_MAX);
        return NULL;
    }
    if (memchr(buf, '\0', n)) {
        free(buf);
        eva_diag_set(d, path, 0, 0, "file contains a NUL byte; expected a text file");
        return NULL;
    }
    buf[n] = '\0';
    return buf;
}

void eva_dirname(const char *path, char *buf, size_t n)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(buf, n, ".");
    else if (slash == path)
        snprintf(buf, n, "/");
    else
        snprintf(buf, n, "%.*s", (int)(slash - path), path);
}

/* ---- temporaries removed on a signal ----------------------------------- */

#define LIVE_MAX 32
static char live_name[LIVE_MAX][EVA_PATH_MAX];     /* temporaries being written */
static volatile sig_atomic_t live_used[LIVE_MAX];  /* 1 while live_name[i] exists */
static pthread_mutex_t live_lock = PTHREAD_MUTEX_INITIALIZER;

/* The signals that remove the temporaries. */
static const int cleanup_sigs[] = { SIGINT, SIGTERM, SIGHUP, SIGPIPE };

static void cleanup_signals(sigset_t *set)
{
    size_t i;
    sigemptyset(set);
    for (i = 0; i < sizeof cleanup_sigs / sizeof cleanup_sigs[0]; i++)
        sigaddset(set, cleanup_sigs[i]);
}

static int live_add(const char *tmp)
{
    int i, slot = -1;
    pthread_mutex_lock(&live_lock);
    for (i = 0; i < LIVE_MAX && slot < 0; i++)
        if (!live_used[i]) {
            memcpy(live_name[i], tmp, strlen(tmp) + 1);
            /* the name is complete before a handler can see the slot */
            atomic_signal_fence(memory_order_seq_cst);
            live_used[i] = 1;
            slot = i;
        }
    pthread_mutex_unlock(&live_lock);
    return slot;
}

static void live_drop(int slot)
{
    if (slot >= 0)
        live_used[slot] = 0;
}

static void cleanup_handler(int sig)
{
    sigset_t set;
    int i;
    for (i = 0; i < LIVE_MAX; i++)
        if (live_used[i])
            unlink(live_name[i]);
    /* die by the same signal, so that the parent sees what ended us */
    signal(sig, SIG_DFL);
    sigemptyset(&set);
    sigaddset(&set, sig);
    pthread_sigmask(SIG_UNBLOCK, &set, NULL);
    raise(sig);
    _exit(128 + sig);
}

void eva_atomic_cleanup_on_signals(void)
{
    size_t i;
    for (i = 0; i < sizeof cleanup_sigs / sizeof cleanup_sigs[0]; i++) {
        struct sigaction sa, old;
        if (sigaction(cleanup_sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue; /* nohup and friends: stay ignored */
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = cleanup_handler;
        sigfillset(&sa.sa_mask);
        sigaction(cleanup_sigs[i], &sa, NULL);
    }
}

/* ---- atomic writes ----------------------------------------------------- */

/* path with every symbolic link of its last component followed (textually,
 * so that a link to a file that does not exist yet names where to create
 * it). Returns 0 or an errno value. */
static int follow_links(const char *path, char *out, size_t n)
{
    char cur[EVA_PATH_MAX], link[EVA_PATH_MAX], dir[EVA_PATH_MAX], next[2 * EVA_PATH_MAX];
    int hops;
    if (strlen(path) >= sizeof cur)
        return ENAMETOOLONG;
    memcpy(cur, path, strlen(path) + 1);
    for (hops = 0; hops < 40; hops++) {
        struct stat st;
        ssize_t k;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode)) {
            if (strlen(cur) >= n)
                return ENAMETOOLONG;
            memcpy(out, cur, strlen(cur) + 1);
            return 0;
        }
        k = readlink(cur, link, sizeof link - 1);
        if (k < 0)
            return errno;
        if (k >= (ssize_t)sizeof link - 1)
            return ENAMETOOLONG;
        link[k] = '\0';
        eva_dirname(cur, dir, sizeof dir);
        if (link[0] == '/')
            snprintf(next, sizeof next, "%s", link);
        else
            snprintf(next, sizeof next, "%s/%s", dir, link);
        if (strlen(next) >= sizeof cur)
            return ENAMETOOLONG;
        memcpy(cur, next, strlen(next) + 1);
    }
    return ELOOP;
}

/* The file standard output already writes to (`--csv /dev/stdout > f`). */
static int is_stdout_file(const struct stat *st)
{
    struct stat so;
    return fstat(STDOUT_FILENO, &so) == 0 && S_ISREG(so.st_mode) && so.st_dev == st->st_dev &&
           so.st_ino == st->st_ino;
}

/* ".BASE.XXXXXX" beside target; BASE shortened so the name fits NAME_MAX. */
static int temp_name(const char *target, char *tmp, size_t n)
{
    char dir[EVA_PATH_MAX];
    const char *base = strrchr(target, '/');
    size_t blen;
    base = base ? base + 1 : target;
    blen = strlen(base);
    if (blen + 8 > NAME_MAX)
        blen = NAME_MAX - 8;
    eva_dirname(target, dir, sizeof dir);
    if ((size_t)snprintf(tmp, n, "%s/.%.*s.XXXXXX", dir, (int)blen, base) >= n)
        return -1;
    return 0;
}

/* The temporary takes the mode and owner of the file it will replace. */
static void copy_mode(int fd, const char *target)
{
    struct stat st;
    if (stat(target, &st) == 0 && S_ISREG(st.st_mode)) {
        (void)fchmod(fd, st.st_mode & 07777);
        if (fchown(fd, st.st_uid, st.st_gid) != 0)
            (void)fchown(fd, (uid_t)-1, st.st_gid); /* not root: the group at least */
        (void)fchmod(fd, st.st_mode & 07777);        /* chown may clear set-id bits */
    } else {
        /* mkstemp makes 0600; give a new file the mode a plain fopen would */
        mode_t mask = umask(0);
        umask(mask);
        (void)fchmod(fd, 0666 & ~mask);
    }
}

/* Open in place: devices, FIFOs, terminals, and standard output's file. */
static int open_in_place(eva_atomic *a, const struct stat *st, eva_diag *d)
{
    if (S_ISREG(st->st_mode)) {
        fflush(stdout);
        a->fp = stdout;
        return 0;
    }
    a->fp = fopen(a->path, "w");
    if (!a->fp)
        return eva_diag_set(d, a->path, 0, 0, "cannot write: %s", strerror(errno));
    return 0;
}

int eva_atomic_open(eva_atomic *a, const char *path, eva_diag *d)
{
    sigset_t cleanup_set, old_mask;
    struct stat st;
    const char *base;
    int fd, e;
    memset(a, 0, sizeof *a);
    a->slot = -1;
    if (strlen(path) >= sizeof a->path - 16)
        return eva_diag_set(d, NULL, 0, 0, "output path is too long: %.60s...", path);
    snprintf(a->path, sizeof a->path, "%s", path);
    if (strcmp(path, "-") == 0) {
        a->fp = stdout;
        return 0;
    }
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode))
            return eva_diag_set(d, path, 0, 0, "is a directory, expected a file");
        if (!S_ISREG(st.st_mode) || is_stdout_file(&st))
            return open_in_place(a, &st, d);
        /* A file its owner made read-only stays as it is: renaming the
         * temporary over it would replace it all the same (only the
         * directory's permission counts), against what the mode says. */
        if (access(path, W_OK) != 0)
            return eva_diag_set(d, path, 0, 0, "cannot write: %s (a read-only file is not "
                                "replaced)", strerror(errno));
    } else if (errno != ENOENT) {
        return eva_diag_set(d, path, 0, 0, "cannot write: %s", strerror(errno));
    }
    if ((e = follow_links(path, a->target, sizeof a->target)) != 0)
        return eva_diag_set(d, path, 0, 0, "cannot write: %s", strerror(e));
    base = strrchr(a->target, '/');
    base = base ? base + 1 : a->target;
    if (!*base)
        return eva_diag_set(d, path, 0, 0, "output path names a directory, expected a file");
    cleanup_signals(&cleanup_set);
    if (temp_name(a->target, a->tmp, sizeof a->tmp) != 0) {
        a->tmp[0] = '\0';
        return eva_diag_set(d, NULL, 0, 0, "output path is too long: %.60s...", path);
    }
    /* No signal between creating the temporary and listing it for removal. */
    pthread_sigmask(SIG_BLOCK, &cleanup_set, &old_mask);
    fd = mkstemp(a->tmp);
    e = errno;
    if (fd >= 0)
        a->slot = live_add(a->tmp);
    pthread_sigmask(SIG_SETMASK, &old_mask, NULL);
    if (fd < 0) {
        a->tmp[0] = '\0';
        return eva_diag_set(d, path, 0, 0, "cannot write: %s", strerror(e));
    }
    copy_mode(fd, a->target);
    a->fp = fdopen(fd, "w");
    if (!a->fp) {
        e = errno;
        close(fd);
        eva_atomic_abort(a);
        return eva_diag_set(d, path, 0, 0, "cannot write: %s", strerror(e));
    }
    return 0;
}

int eva_atomic_commit(eva_atomic *a, eva_diag *d)
{
    int bad, e;
    if (a->fp == stdout) {
        bad = fflush(stdout) != 0 || ferror(stdout);
        e = errno;
        a->fp = NULL;
        if (!bad)
            return 0;
        clearerr(stdout); /* told here; not again at the end of the command */
        if (strcmp(a->path, "-") == 0)
            return eva_diag_set(d, NULL, 0, 0, "write error on standard output: %s",
                                strerror(e ? e : EIO));
        return eva_diag_set(d, a->path, 0, 0, "write error: %s", strerror(e ? e : EIO));
    }
    if (!a->tmp[0]) {
        /* written in place (a device or pipe) */
        bad = fflush(a->fp) != 0 || ferror(a->fp);
        e = errno;
        if (fclose(a->fp) != 0 && !bad) {
            bad = 1;
            e = errno;
        }
        a->fp = NULL;
        return bad ? eva_diag_set(d, a->path, 0, 0, "write error: %s", strerror(e ? e : EIO))
                   : 0;
    }
    bad = fflush(a->fp) != 0 || ferror(a->fp);
    e = errno;
    if (!bad && fsync(fileno(a->fp)) != 0) {
        bad = 1;
        e = errno;
    }
    if (fclose(a->fp) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    a->fp = NULL;
    if (bad) {
        eva_atomic_abort(a);
        return eva_diag_set(d, a->path, 0, 0, "write error: %s", strerror(e ? e : EIO));
    }
    if (rename(a->tmp, a->target) != 0) {
        e = errno;
        eva_atomic_abort(a);
        return eva_diag_set(d, a->path, 0, 0, "cannot rename into place: %s", strerror(e));
    }
    live_drop(a->slot);
    a->slot = -1;
    a->tmp[0] = '\0';
    return 0;
}

void eva_atomic_abort(eva_atomic *a)
{
    if (a->fp && a->fp != stdout)
        fclose(a->fp);
    a->fp = NULL;
    if (a->tmp[0])
        unlink(a->tmp);
    live_drop(a->slot);
    a->slot = -1;
    a->tmp[0] = '\0';
}

/* ---- output path checks ------------------------------------------------ */

int eva_output_check(const char *path, eva_diag *d)
{
    struct stat st;
    eva_atomic a;
    if (strcmp(path, "-") == 0)
        return 0;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
        /* a device or FIFO: opening it could block or have effects */
        if (access(path, W_OK) != 0)
            return eva_diag_set(d, path, 0, 0, "cannot write: %s", strerror(errno));
        return 0;
    }
    if (eva_atomic_open(&a, path, d) != 0)
        return -1;
    eva_atomic_abort(&a);
    return 0;
}

typedef struct {
    int kind;              /* 0 not comparable (stdout, device), 1 exists, 2 to be created */
    dev_t dev;             /* device of the file, or of its directory (kind 2) */
    ino_t ino;             /* inode of the file, or of its directory (kind 2) */
    char base[NAME_MAX + 1]; /* name in that directory (kind 2) */
} file_id;

static void identify(const char *path, file_id *id)
{
    struct stat st;
    char target[EVA_PATH_MAX], dir[EVA_PATH_MAX];
    const char *base;
    memset(id, 0, sizeof *id);
    if (strcmp(path, "-") == 0)
        return;
    if (stat(path, &st) == 0) {
        if (S_ISREG(st.st_mode)) {
            id->kind = 1;
            id->dev = st.st_dev;
            id->ino = st.st_ino;
        }
        return;
    }
    if (follow_links(path, target, sizeof target) != 0)
        return;
    eva_dirname(target, dir, sizeof dir);
    base = strrchr(target, '/');
    base = base ? base + 1 : target;
    if (stat(dir, &st) != 0 || strlen(base) > NAME_MAX)
        return;
    id->kind = 2;
    id->dev = st.st_dev;
    id->ino = st.st_ino;
    memcpy(id->base, base, strlen(base) + 1);
}

static int same_id(const file_id *a, const file_id *b)
{
    return a->kind != 0 && a->kind == b->kind && a->dev == b->dev && a->ino == b->ino &&
           (a->kind == 1 || strcmp(a->base, b->base) == 0);
}

/* The first of p[0..n) that names the file id names; -1 when none does. */
static int same_file_in(const file_id *id, const eva_named_path *p, int n)
{
    int j;
    for (j = 0; j < n; j++) {
        file_id x;
        identify(p[j].path, &x);
        if (same_id(id, &x))
            return j;
    }
    return -1;
}

int eva_outputs_check(const eva_named_path *outs, int nout, const eva_named_path *ins, int nin,
                      eva_diag *d)
{
    int i, j;
    for (i = 0; i < nout; i++) {
        file_id oi;
        if (eva_output_check(outs[i].path, d) != 0)
            return -1;
        identify(outs[i].path, &oi);
        if ((j = same_file_in(&oi, ins, nin)) >= 0)
            return eva_diag_set(d, outs[i].path, 0, 0,
                                "%s names the same file as %s (%s); refusing to overwrite an "
                                "input", outs[i].role, ins[j].role, ins[j].path);
        if ((j = same_file_in(&oi, outs, i)) >= 0)
            return eva_diag_set(d, outs[i].path, 0, 0,
                                "%s names the same file as %s (%s); give each output its own "
                                "file", outs[i].role, outs[j].role, outs[j].path);
    }
    return 0;
}

int eva_write_text(const char *path, const char *text, eva_diag *d)
{
    eva_atomic a;
    if (eva_atomic_open(&a, path, d) != 0)
        return -1;
    if (fputs(text, a.fp) == EOF || ferror(a.fp)) {
        eva_atomic_abort(&a);
        return eva_diag_set(d, path, 0, 0, "write error");
    }
    return eva_atomic_commit(&a, d);
}

int eva_write_owned(const char *path, char *text, const char *what, eva_diag *d)
{
    int rc;
    if (!text)
        return eva_diag_set(d, path, 0, 0, "out of memory while formatting %s", what);
    rc = eva_write_text(path, text, d);
    free(text);
    return rc;
}

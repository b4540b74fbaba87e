/* fileio.c — bounded reads and atomic writes. */
#define _POSIX_C_SOURCE 200809L
#include "fileio.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

char *eva_read_file(const char *path, eva_diag *d)
{
    FILE *fp = fopen(path, "rb");
    char *buf;
    size_t n = 0, cap = 4096;
    if (!fp) {
        eva_diag_set(d, path, 0, 0, "cannot open: %s", strerror(errno));
        return NULL;
    }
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

int eva_atomic_open(eva_atomic *a, const char *path, eva_diag *d)
{
    char dir[EVA_PATH_MAX];
    const char *base;
    int fd;
    memset(a, 0, sizeof *a);
    if (strlen(path) >= sizeof a->path - 16)
        return eva_diag_set(d, NULL, 0, 0, "output path is too long: %.60s...", path);
    snprintf(a->path, sizeof a->path, "%s", path);
    if (strcmp(path, "-") == 0) {
        a->fp = stdout;
        return 0;
    }
    {
        /* A device or pipe (/dev/null, /dev/stdout, a fifo) is written in
         * place: renaming a temporary over it would replace the device. */
        struct stat st;
        if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
            if (S_ISDIR(st.st_mode))
                return eva_diag_set(d, path, 0, 0, "is a directory, expected a file");
            a->fp = fopen(path, "w");
            if (!a->fp)
                return eva_diag_set(d, path, 0, 0, "cannot write: %s", strerror(errno));
            return 0;
        }
    }
    eva_dirname(path, dir, sizeof dir);
    base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (!*base)
        return eva_diag_set(d, path, 0, 0, "output path names a directory, expected a file");
    if (strlen(dir) + strlen(base) + 10 >= sizeof a->tmp)
        return eva_diag_set(d, NULL, 0, 0, "output path is too long: %.60s...", path);
    memcpy(a->tmp, dir, strlen(dir));
    a->tmp[strlen(dir)] = '\0';
    strcat(a->tmp, "/.");
    strcat(a->tmp, base);
    strcat(a->tmp, ".XXXXXX");
    fd = mkstemp(a->tmp);
    if (fd < 0) {
        a->tmp[0] = '\0';
        return eva_diag_set(d, path, 0, 0, "cannot write: %s", strerror(errno));
    }
    {
        /* mkstemp makes 0600; give the file the mode a plain fopen would. */
        mode_t mask = umask(0);
        umask(mask);
        (void)fchmod(fd, 0666 & ~mask);
    }
    a->fp = fdopen(fd, "w");
    if (!a->fp) {
        close(fd);
        unlink(a->tmp);
        a->tmp[0] = '\0';
        return eva_diag_set(d, path, 0, 0, "cannot write: %s", strerror(errno));
    }
    return 0;
}

int eva_atomic_commit(eva_atomic *a, eva_diag *d)
{
    int bad;
    if (a->fp == stdout) {
        bad = fflush(stdout) != 0;
        a->fp = NULL;
        return bad ? eva_diag_set(d, NULL, 0, 0, "write error on standard output") : 0;
    }
    if (!a->tmp[0]) {
        /* written in place (a device or pipe) */
        bad = fflush(a->fp) != 0 || ferror(a->fp);
        if (fclose(a->fp) != 0)
            bad = 1;
        a->fp = NULL;
        return bad ? eva_diag_set(d, a->path, 0, 0, "write error: %s", strerror(errno)) : 0;
    }
    bad = fflush(a->fp) != 0 || ferror(a->fp);
    if (!bad)
        bad = fsync(fileno(a->fp)) != 0;
    if (fclose(a->fp) != 0)
        bad = 1;
    a->fp = NULL;
    if (bad) {
        int e = errno;
        unlink(a->tmp);
        a->tmp[0] = '\0';
        return eva_diag_set(d, a->path, 0, 0, "write error: %s", strerror(e));
    }
    if (rename(a->tmp, a->path) != 0) {
        int e = errno;
        unlink(a->tmp);
        a->tmp[0] = '\0';
        return eva_diag_set(d, a->path, 0, 0, "cannot rename into place: %s", strerror(e));
    }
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
    a->tmp[0] = '\0';
}

/* html.c — self-contained HTML pages (see html.h).
 *
 * Figures: the caller's gnuplot script is written into a fresh temporary
 * directory, gnuplot runs it there with fmt="svg" and out="file" (the
 * settings every evadyn script takes, gnuplot.h), and each SVG is copied
 * into the page without its XML prolog, which HTML does not allow. The
 * directory is removed whatever happens.
 */
#define _POSIX_C_SOURCE 200809L
#include "html.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "evadyn.h"

/* Length of the valid UTF-8 sequence at p (1..4), 0 when it is not one. */
static int utf8_len(const unsigned char *p)
{
    int n, i;
    unsigned cp;
    if (p[0] < 0x80)
        return 1;
    if (p[0] >= 0xc2 && p[0] <= 0xdf)
        n = 2, cp = p[0] & 0x1fu;
    else if (p[0] >= 0xe0 && p[0] <= 0xef)
        n = 3, cp = p[0] & 0x0fu;
    else if (p[0] >= 0xf0 && p[0] <= 0xf4)
        n = 4, cp = p[0] & 0x07u;
    else
        return 0;
    for (i = 1; i < n; i++) {
        if ((p[i] & 0xc0) != 0x80)
            return 0;
        cp = (cp << 6) | (p[i] & 0x3fu);
    }
    /* overlong forms, surrogates and values past U+10FFFF */
    if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10ffff)) ||
        (cp >= 0xd800 && cp <= 0xdfff))
        return 0;
    return n;
}

void html_text(FILE *out, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        int n = utf8_len(p);
        if (n == 0 || (*p < 0x20 && *p != '\n' && *p != '\t') || *p == 0x7f) {
            fputs("\xef\xbf\xbd", out);   /* U+FFFD */
            p++;
            continue;
        }
        switch (*p) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        default: fwrite(p, 1, (size_t)n, out); break;
        }
        p += n;
    }
}

void html_page_begin(FILE *out, const char *title)
{
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>", out);
    html_text(out, title);
    fputs("</title>\n<style>\n"
          "body { font-family: sans-serif; margin: 1.5em auto; max-width: 1200px; "
          "padding: 0 1em; color: #111; }\n"
          "h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; "
          "border-bottom: 1px solid #ccc; }\n"
          "pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }\n"
          "table { border-collapse: collapse; } td, th { padding: 0.2em 0.8em; "
          "text-align: left; border-bottom: 1px solid #ddd; }\n"
          ".ok { color: #11691e; } .exceeded, .failed { color: #b00020; font-weight: bold; }\n"
          ".atlimit { color: #9a6700; }\n"
          "div.figure { margin: 1em 0; } div.figure img { max-width: 100%; height: auto; }\n"
          "p.caption { font-size: 0.9em; color: #444; }\n"
          "</style>\n</head>\n<body>\n",
          out);
}

void html_page_end(FILE *out)
{
    fputs("</body>\n</html>\n", out);
}

void html_pre(FILE *out, const char *cls, const char *text)
{
    if (cls) {
        fputs("<pre class=\"", out);
        html_text(out, cls);
        fputs("\">", out);
    } else {
        fputs("<pre>", out);
    }
    html_text(out, text);
    fputs("</pre>\n", out);
}

/* ---------------------------------------------------------------------- */
/* Figures                                                                 */

/* Run `prog -e SETTINGS script` in dir, output to dir/gnuplot.log. Returns
 * the exit status, 127 when prog could not be started, -1 on fork failure. */
static int run_gnuplot(const char *prog, const char *dir, const char *script)
{
    pid_t pid = fork();
    int status;
    if (pid < 0)
        return -1;
    if (pid == 0) {
        int devnull = open("/dev/null", O_RDONLY);
        int log;
        if (chdir(dir) != 0)
            _exit(126);
        log = open("gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (devnull >= 0)
            dup2(devnull, 0);
        if (log >= 0) {
            dup2(log, 1);
            dup2(log, 2);
        }
        execlp(prog, prog, "-e", "fmt=\"svg\"; out=\"file\"", script, (char *)NULL);
        _exit(127);
    }
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* Base64 of a whole stream (RFC 4648), in lines of 76 characters. */
static void put_base64(FILE *out, FILE *in)
{
    static const char abc[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    unsigned char b[3];
    size_t got;
    int col = 0;
    while ((got = fread(b, 1, 3, in)) > 0) {
        unsigned v = (unsigned)b[0] << 16 | (got > 1 ? (unsigned)b[1] << 8 : 0u) |
                     (got > 2 ? b[2] : 0u);
        fputc(abc[v >> 18 & 63], out);
        fputc(abc[v >> 12 & 63], out);
        fputc(got > 1 ? abc[v >> 6 & 63] : '=', out);
        fputc(got > 2 ? abc[v & 63] : '=', out);
        if ((col += 4) >= 76) {
            fputc('\n', out);
            col = 0;
        }
        if (got < 3)
            break;
    }
}

/* An SVG file as an image in the page. The SVG goes in a data: URI rather
 * than as an <svg> element so that the page is valid HTML to any parser
 * (HTML 4 validators such as xmllint --html reject inline SVG elements),
 * and the figure still travels inside the page. Returns 0, or -1 when the
 * file is missing or not an SVG. */
static int put_svg(FILE *out, const char *path, const char *alt)
{
    FILE *fp = fopen(path, "rb");
    char head[512];
    size_t n;
    if (!fp)
        return -1;
    n = fread(head, 1, sizeof head - 1, fp);
    head[n] = '\0';
    if (!strstr(head, "<svg")) {
        fclose(fp);
        return -1;
    }
    rewind(fp);
    fputs("<img alt=\"", out);
    html_text(out, alt);
    fputs("\" src=\"data:image/svg+xml;base64,\n", out);
    put_base64(out, fp);
    fputs("\"/>\n", out);
    fclose(fp);
    return 0;
}

/* Remove the files evadyn put in dir, then dir. */
static void remove_dir(const char *dir, const char *const *suffix, int nfig)
{
    char p[EVA_PATH_MAX + 64];
    int i;
    snprintf(p, sizeof p, "%s/fig.gp", dir);
    unlink(p);
    snprintf(p, sizeof p, "%s/gnuplot.log", dir);
    unlink(p);
    for (i = 0; i < nfig; i++) {
        snprintf(p, sizeof p, "%s/fig%s.svg", dir, suffix[i]);
        unlink(p);
    }
    rmdir(dir);
}

/* The first line of gnuplot's log, for the message when it fails. */
static void log_line(const char *dir, char *buf, size_t n)
{
    char p[EVA_PATH_MAX + 64];
    FILE *fp;
    buf[0] = '\0';
    snprintf(p, sizeof p, "%s/gnuplot.log", dir);
    fp = fopen(p, "r");
    if (!fp)
        return;
    while (fgets(buf, (int)n, fp)) {
        buf[strcspn(buf, "\n")] = '\0';
        if (buf[strspn(buf, " \t^")] != '\0')
            break;
    }
    fclose(fp);
}

int html_gnuplot_figures(FILE *out, html_gp_writer write, const void *user,
                         const char *const *suffix, const char *const *caption, int nfig,
                         eva_diag *d)
{
    const char *prog = getenv("EVADYN_GNUPLOT");
    const char *tmpdir = getenv("TMPDIR");
    char dir[EVA_PATH_MAX], script[EVA_PATH_MAX + 16], svg[EVA_PATH_MAX + 64];
    FILE *fp;
    int i, rc;

    /* Stage 1: a private directory for the script and its figures. */
    if (!prog || !*prog)
        prog = "gnuplot";
    snprintf(dir, sizeof dir, "%s/evadyn-report.XXXXXX", tmpdir && *tmpdir ? tmpdir : "/tmp");
    if (!mkdtemp(dir))
        return eva_diag_set(d, NULL, 0, 0, "cannot make a temporary directory for the "
                            "figures: %s", strerror(errno));
    snprintf(script, sizeof script, "%s/fig.gp", dir);

    /* Stage 2: the script, then gnuplot on it. */
    fp = fopen(script, "w");
    if (!fp) {
        remove_dir(dir, suffix, nfig);
        return eva_diag_set(d, script, 0, 0, "cannot write: %s", strerror(errno));
    }
    /* The script names its figures relative to where gnuplot runs (the
     * directory), so its text, and so the page, do not depend on where the
     * temporary directory is. */
    write(user, "fig.gp", fp);
    if (fclose(fp) != 0) {
        remove_dir(dir, suffix, nfig);
        return eva_diag_set(d, script, 0, 0, "write error: %s", strerror(errno));
    }
    rc = run_gnuplot(prog, dir, "fig.gp");
    if (rc == 127) {
        remove_dir(dir, suffix, nfig);
        return eva_diag_set(d, NULL, 0, 0, "the figures need gnuplot, which is not installed "
                            "('%s' not found): install the Debian package gnuplot-nox", prog);
    }
    if (rc != 0) {
        char why[200];
        log_line(dir, why, sizeof why);
        remove_dir(dir, suffix, nfig);
        return eva_diag_set(d, NULL, 0, 0, "gnuplot failed rendering the figures (status %d)%s%s",
                            rc, why[0] ? ": " : "", why);
    }

    /* Stage 3: each figure inline, with its caption. */
    for (i = 0; i < nfig; i++) {
        snprintf(svg, sizeof svg, "%s/fig%s.svg", dir, suffix[i]);
        fputs("<div class=\"figure\">\n", out);
        if (put_svg(out, svg, caption[i]) != 0) {
            remove_dir(dir, suffix, nfig);
            return eva_diag_set(d, NULL, 0, 0, "gnuplot wrote no figure %s", svg);
        }
        fputs("<p class=\"caption\">", out);
        html_text(out, caption[i]);
        fputs("</p>\n</div>\n", out);
    }
    remove_dir(dir, suffix, nfig);
    return 0;
}

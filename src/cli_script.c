/* cli_script.c — `evadyn script FILE|-`: a scripted session (SPEC §7), one
 * ses_command a line, with the script's own positions in messages. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cliopt.h"
#include "diag.h"
#include "evadyn.h"
#include "fileio.h"
#include "session.h"

/* "evadyn: NAME:LINE: message", the message's control bytes escaped (a
 * script line echoed in a message must not drive the terminal). */
static void script_msg(FILE *err, const char *name, int line, const eva_diag *d)
{
    char buf[EVA_PATH_MAX + 700], at[EVA_PATH_MAX + 32];
    eva_diag_format(d, buf, sizeof buf);
    snprintf(at, sizeof at, "%s:%d: ", name, line);
    fputs("evadyn: ", err);
    eva_print_escaped(err, at);
    eva_print_escaped(err, buf);
    fputc('\n', err);
}

/* One line of the script into line; 1 read, 0 at the end, -1 with diag
 * for a line that is too long or holds a NUL byte. */
static int read_line(FILE *fp, char *line, size_t size, eva_diag *d)
{
    size_t n;
    int c;
    if (!fgets(line, (int)size, fp))
        return 0;
    n = strlen(line);
    if (n > 0 && (line[n - 1] == '\n' || feof(fp)))
        return 1;
    /* fgets stops early only at a newline, the end or a full buffer:
     * anything else is a NUL byte inside the line. */
    if (n + 1 < size)
        return eva_diag_set(d, NULL, 0, 0, "line contains a NUL byte; expected text");
    while ((c = fgetc(fp)) != EOF && c != '\n')
        ;
    return eva_diag_set(d, NULL, 0, 0, "line is longer than %d characters", EVA_LINE_MAX);
}

int cli_script(const char *path, FILE *out, FILE *err)
{
    FILE *fp = stdin;
    const char *name = "<stdin>";
    eva_session *s;
    char line[EVA_LINE_MAX + 2];
    int lineno = 0, status = EVA_EXIT_OK, rc;
    eva_diag d;

    /* Stage 1: the script (a regular file or standard input) and a session. */
    if (strcmp(path, "-") != 0) {
        name = path;
        if (!(fp = eva_open_input(path, &d))) {
            eva_diag_print(&d, err);
            return EVA_EXIT_INPUT;
        }
    }
    if (!(s = ses_new())) {
        fprintf(err, "evadyn: out of memory\n");
        if (fp != stdin)
            fclose(fp);
        return EVA_EXIT_INPUT;
    }
    if (fp != stdin)
        ses_protect(s, path); /* no export or save over the script being read */

    /* Stage 2: one command a line; the first error stops the script. */
    while ((rc = read_line(fp, line, sizeof line, &d)) != 0) {
        lineno++;
        if (rc > 0)
            rc = ses_command(s, line, out, &d);
        if (cli_out_check(out, err) != 0) {
            status = EVA_EXIT_INPUT;
            break;
        }
        if (rc != 0)
            script_msg(err, name, lineno, &d);
        if (rc < 0) {
            status = EVA_EXIT_INPUT;
            break;
        }
    }

    /* Stage 3: the status says how the last run went. */
    if (status == EVA_EXIT_OK && ferror(fp)) {
        fprintf(err, "evadyn: ");
        eva_print_escaped(err, name);
        fprintf(err, ": read error\n");
        status = EVA_EXIT_INPUT;
    }
    if (status == EVA_EXIT_OK && s->run_state == EVA_OUTCOME_FAILED)
        status = EVA_EXIT_SIM;
    if (fp != stdin)
        fclose(fp);
    ses_free(s);
    return status;
}

int cli_script_main(int argc, char **argv)
{
    if (argc != 2)
        return cli_usage_error("'script' needs one file (or - for standard input)%s", "");
    return cli_script(argv[1], stdout, stderr);
}

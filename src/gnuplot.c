/* gnuplot.c — plumbing of evadyn's gnuplot scripts (see gnuplot.h). */
#include "gnuplot.h"

#include <string.h>

#include "evadyn.h"

/* A backquote is escaped too: gnuplot runs `...` as a shell command even
 * inside double quotes, so a scenario name must not be able to put one
 * there. */
void gp_str(FILE *out, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    fputc('"', out);
    for (; *p; p++) {
        if (*p == '"' || *p == '\\' || *p == '`')
            fputc('\\', out);
        fputc(*p < 0x20 ? ' ' : *p, out);
    }
    fputc('"', out);
}

void gp_base(const char *target, char *buf, size_t n)
{
    static const char *const ext[] = {".gp", ".gnuplot", ".plt", ".plot"};
    size_t len, i;
    if (!target || !*target || strcmp(target, "-") == 0) {
        snprintf(buf, n, "evadyn-plot");
        return;
    }
    len = strlen(target);
    for (i = 0; i < sizeof ext / sizeof ext[0]; i++) {
        size_t el = strlen(ext[i]);
        const char *slash = strrchr(target, '/');
        size_t baselen = slash ? len - (size_t)(slash + 1 - target) : len;
        if (baselen > el && strcmp(target + len - el, ext[i]) == 0) {
            snprintf(buf, n, "%.*s", (int)(len - el), target);
            return;
        }
    }
    snprintf(buf, n, "%s", target);
}

/* Text on one line of a comment: control characters as spaces. */
static void put_oneline(FILE *out, const char *s)
{
    for (; *s; s++)
        fputc((unsigned char)*s < 0x20 ? ' ' : *s, out);
}

void gp_preamble(FILE *out, const char *target, const char *title, const char *data,
                 const char *const *suffix, const char *const *what, int nfig, int width,
                 int height)
{
    char base[EVA_PATH_MAX + 8], shown[EVA_PATH_MAX];
    int i;
    gp_base(target, base, sizeof base);
    snprintf(shown, sizeof shown, "%s",
             (target && *target && strcmp(target, "-") != 0) ? target : "FILE.gp");
    fprintf(out, "# evadyn %s: gnuplot script of ", EVA_VERSION);
    put_oneline(out, title);
    fprintf(out, "\n# Self-contained: %s is in the datablocks below.\n#\n#   gnuplot ", data);
    put_oneline(out, shown);
    for (i = 0; i < nfig; i++) {
        fprintf(out, "\n#       %s ", i == 0 ? "writes" : "and");
        put_oneline(out, base);
        fprintf(out, "%s.png (%s)", suffix[i], what[i]);
    }
    fprintf(out, "\n#   gnuplot -p ");
    put_oneline(out, shown);
    fprintf(out, "\n"
                 "#       the same, and keeps the figure%s open in window%s when gnuplot's\n"
                 "#       default terminal is interactive (qt, wxt, x11, aqua, windows)\n",
            nfig > 1 ? "s" : "", nfig > 1 ? "s" : "");
    fprintf(out, "#   gnuplot -e 'fmt=\"svg\"' ");
    put_oneline(out, shown);
    fprintf(out, "       svg (or \"pdf\") instead of png\n#   gnuplot -e 'out=\"file\"' ");
    put_oneline(out, shown);
    fprintf(out, "      files only, never a window\n#   gnuplot -p -e 'out=\"window\"' ");
    put_oneline(out, shown);
    fprintf(out, " windows only\n"
                 "#\n"
                 "# Settings: edit them here, or set them with -e before the script name.\n"
                 "#   fmt            \"png\" (pngcairo), \"svg\" or \"pdf\" (pdfcairo)\n"
                 "#   out            \"auto\" (files, plus windows when the default terminal is\n"
                 "#                  interactive), \"file\" or \"window\"\n"
                 "#   base           output path without extension (\"");
    put_oneline(out, base);
    fprintf(out, "\"); relative to\n"
                 "#                  the directory gnuplot runs in, like the script's own path\n"
                 "#   width, height  figure size in pixels (pdf: 100 pixels to the inch)\n");
    fprintf(out, "if (!exists(\"fmt\")) fmt = \"png\"\n");
    fprintf(out, "if (!exists(\"out\")) out = \"auto\"\n");
    fprintf(out, "if (!exists(\"base\")) base = ");
    gp_str(out, base);
    fprintf(out, "\nif (!exists(\"width\")) width = %d\n", width);
    fprintf(out, "if (!exists(\"height\")) height = %d\n\n", height);
}

void gp_destinations(FILE *out)
{
    fprintf(out,
            "# where the figures go\n"
            "startterm = GPVAL_TERM\n"
            "interactive = (startterm eq \"qt\" || startterm eq \"wxt\" || startterm eq \"x11\" "
            "|| startterm eq \"aqua\" || startterm eq \"windows\")\n"
            "sizedwin = (startterm eq \"qt\" || startterm eq \"wxt\" || startterm eq \"x11\")\n"
            "winw = 1100\nwinh = 800\n"
            "ext = (fmt eq \"svg\") ? \"svg\" : (fmt eq \"pdf\") ? \"pdf\" : \"png\"\n"
            "dests = (out eq \"file\") ? \"file\" : (out eq \"window\") ? (interactive ? "
            "\"window\" : \"file\") : (interactive ? \"file window\" : \"file\")\n"
            "if (out eq \"window\" && !interactive) print \"evadyn plot: no interactive "
            "terminal, writing files\"\n\n");

}

void gp_terminal(FILE *out, const char *suffix, int id)
{
    fprintf(out,
            "    if (dest eq \"file\") {\n"
            "        if (ext eq \"svg\") {\n"
            "            set terminal svg size width,height dynamic font \"sans,12\" noenhanced "
            "background \"white\"\n"
            "        } else {\n"
            "            if (ext eq \"pdf\") {\n"
            "                set terminal pdfcairo size width/100.0,height/100.0 font \"sans,10\" lw 1.5 "
            "noenhanced\n"
            "            } else {\n"
            "                set terminal pngcairo size width,height font \"sans,12\" "
            "noenhanced background \"white\"\n"
            "            }\n"
            "        }\n"
            "        set output base.\"%s.\".ext\n"
            "    } else {\n"
            "        if (sizedwin) {\n"
            "            eval sprintf(\"set terminal %%s %d size %%d,%%d noenhanced\", startterm, "
            "winw, winh)\n"
            "        } else {\n"
            "            eval sprintf(\"set terminal %%s %d noenhanced\", startterm)\n"
            "        }\n"
            "    }\n",
            suffix, id, id);
}

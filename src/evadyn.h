/* evadyn.h — project-wide constants: limits, exit status, version. */
#ifndef EVADYN_H
#define EVADYN_H

#define EVA_VERSION "0.1.0"

/* Exit status contract (SPEC §1). */
enum {
    EVA_EXIT_OK = 0,      /* success; with --check all joints within limits */
    EVA_EXIT_LIMIT = 1,   /* a limit was exceeded under --check */
    EVA_EXIT_INPUT = 2,   /* usage or input error */
    EVA_EXIT_SIM = 3      /* the simulation could not be carried out */
};

/* Bounds on input, so hostile files cannot ask for unbounded resources. */
#define EVA_MAX_BODIES    64          /* bodies in a model (bit masks are 64 wide) */
#define EVA_NAME_MAX      32          /* body / joint name, including NUL */
#define EVA_PATH_MAX      1024        /* file paths, including NUL */
#define EVA_LINE_MAX      4096        /* characters in one input line */
#define EVA_FILE_MAX      (1L << 20)  /* bytes in one input file */
#define EVA_MAX_SAMPLES   2000000L    /* output samples in one run */

#endif

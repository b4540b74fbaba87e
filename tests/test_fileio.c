/* test_fileio.c — atomic writes through symlinks, long names, kept modes,
 * inputs that are not regular files, and the output path checks. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"

#include "fileio.h"

static char dir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/evadyn-test-fileio-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    char cmd[300];
    (void)state;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void at(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
}

static void put(const char *path, const char *text)
{
    eva_atomic a;
    eva_diag d;
    assert_int_equal(eva_atomic_open(&a, path, &d), 0);
    fputs(text, a.fp);
    assert_int_equal(eva_atomic_commit(&a, &d), 0);
}

static void assert_file(const char *path, const char *text)
{
    eva_diag d;
    char *got = eva_read_file(path, &d);
    assert_non_null(got);
    assert_string_equal(got, text);
    free(got);
}

/* Entries of the test directory, "." and ".." aside. */
static int entries(void)
{
    DIR *dp = opendir(dir);
    struct dirent *e;
    int n = 0;
    assert_non_null(dp);
    while ((e = readdir(dp)))
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            n++;
    closedir(dp);
    return n;
}

static void test_symlink_written_through(void **state)
{
    char target[300], link[300];
    struct stat st;
    (void)state;
    at(target, sizeof target, "target.csv");
    at(link, sizeof link, "link.csv");
    put(target, "old\n");
    assert_int_equal(symlink("target.csv", link), 0);
    put(link, "new\n");
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));      /* the link stays a link */
    assert_file(target, "new\n");          /* and its target has the data */
    assert_int_equal(entries(), 2);        /* no temporary left */
}

static void test_dangling_symlink_creates_target(void **state)
{
    char target[300], link[300];
    struct stat st;
    (void)state;
    at(target, sizeof target, "made.json");
    at(link, sizeof link, "dangling.json");
    assert_int_equal(symlink("made.json", link), 0);
    put(link, "{}\n");
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_file(target, "{}\n");
}

static void test_device_written_in_place(void **state)
{
    char link[300];
    struct stat st;
    (void)state;
    at(link, sizeof link, "null.csv");
    assert_int_equal(symlink("/dev/null", link), 0);
    put(link, "gone\n");
    assert_int_equal(stat("/dev/null", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
}

static void test_name_of_250_bytes(void **state)
{
    char name[251], path[600];
    (void)state;
    memset(name, 'n', 250);
    name[250] = '\0';
    at(path, sizeof path, name);
    put(path, "long\n");
    assert_file(path, "long\n");
    assert_int_equal(entries(), 1);
}

static void test_mode_kept(void **state)
{
    char path[300];
    struct stat st;
    (void)state;
    at(path, sizeof path, "private.eva");
    put(path, "a\n");
    assert_int_equal(chmod(path, 0600), 0);
    put(path, "b\n");
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0600);
    assert_int_equal(st.st_uid, getuid());
    assert_int_equal(chmod(path, 0640), 0);
    put(path, "c\n");
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0640);
    assert_file(path, "c\n");
}

static void test_new_file_mode_follows_umask(void **state)
{
    char path[300];
    struct stat st;
    mode_t old = umask(027);
    (void)state;
    at(path, sizeof path, "new.csv");
    put(path, "x\n");
    umask(old);
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0640);
}

/* A FIFO with no writer would block open(2) for reading forever; the
 * reader refuses it at once. Run in a child with an alarm so that a
 * regression fails instead of hanging the suite. */
static void test_fifo_input_refused(void **state)
{
    char path[300];
    pid_t pid;
    int status;
    (void)state;
    at(path, sizeof path, "in.fifo");
    assert_int_equal(mkfifo(path, 0600), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        eva_diag d;
        char *t;
        alarm(5);
        t = eva_read_file(path, &d);
        _exit(t == NULL && strstr(d.msg, "FIFO") && strstr(d.msg, "regular file") ? 0 : 1);
    }
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
}

static void test_device_and_directory_inputs_refused(void **state)
{
    eva_diag d;
    (void)state;
    assert_null(eva_read_file("/dev/null", &d));
    assert_non_null(strstr(d.msg, "character device"));
    assert_int_equal(eva_input_check(dir, &d), -1);
    assert_non_null(strstr(d.msg, "directory"));
}

static void test_output_equal_to_input_refused(void **state)
{
    char in[300], link[300];
    eva_named_path ins[1], outs[1];
    eva_diag d;
    (void)state;
    at(in, sizeof in, "scn.eva");
    at(link, sizeof link, "alias.csv");
    put(in, "[scenario]\n");
    assert_int_equal(symlink("scn.eva", link), 0);
    ins[0].path = in;
    ins[0].role = "the scenario";
    outs[0].path = link;
    outs[0].role = "--csv";
    assert_int_equal(eva_outputs_check(outs, 1, ins, 1, &d), -1);
    assert_non_null(strstr(d.msg, "the scenario"));
    assert_string_equal(d.file, link);
    assert_int_equal(entries(), 2); /* nothing written, no probe left */
}

static void test_two_outputs_one_file_refused(void **state)
{
    char a[300], b[300];
    eva_named_path outs[2];
    eva_diag d;
    (void)state;
    at(a, sizeof a, "x.csv");
    snprintf(b, sizeof b, "%s/./x.csv", dir); /* not there yet, same name */
    outs[0].path = a;
    outs[0].role = "--csv";
    outs[1].path = b;
    outs[1].role = "--json";
    assert_int_equal(eva_outputs_check(outs, 2, NULL, 0, &d), -1);
    assert_non_null(strstr(d.msg, "--csv"));
    assert_int_equal(entries(), 0); /* the probes left nothing */
    /* devices and standard output may repeat */
    outs[0].path = "/dev/null";
    outs[1].path = "/dev/null";
    assert_int_equal(eva_outputs_check(outs, 2, NULL, 0, &d), 0);
    outs[0].path = "-";
    outs[1].path = "-";
    assert_int_equal(eva_outputs_check(outs, 2, NULL, 0, &d), 0);
}

static void test_output_checks(void **state)
{
    char path[300];
    eva_diag d;
    (void)state;
    at(path, sizeof path, "nodir/x.csv");
    assert_int_equal(eva_output_check(path, &d), -1);
    assert_string_equal(d.file, path);
    assert_int_equal(eva_output_check(dir, &d), -1);
    assert_non_null(strstr(d.msg, "directory"));
    at(path, sizeof path, "fine.csv");
    assert_int_equal(eva_output_check(path, &d), 0);
    assert_int_equal(entries(), 0);
}

/* A signal while a temporary is open removes it; the process dies by the
 * signal (a shell reports 128+signal). */
static void signal_case(int sig)
{
    char path[300];
    pid_t pid;
    int status, p[2];
    at(path, sizeof path, "big.csv");
    assert_int_equal(pipe(p), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        eva_atomic a;
        eva_diag d;
        close(p[0]);
        signal(sig, SIG_DFL);
        eva_atomic_cleanup_on_signals();
        if (eva_atomic_open(&a, path, &d) != 0)
            _exit(1);
        fputs("partial\n", a.fp);
        fflush(a.fp);
        if (write(p[1], "x", 1) != 1)
            _exit(1);
        for (;;)
            pause();
    }
    close(p[1]);
    {
        char c;
        assert_int_equal(read(p[0], &c, 1), 1);
    }
    close(p[0]);
    assert_int_equal(entries(), 1); /* the temporary */
    kill(pid, sig);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFSIGNALED(status));
    assert_int_equal(WTERMSIG(status), sig);
    assert_int_equal(entries(), 0);
}

static void test_signal_removes_temporaries(void **state)
{
    (void)state;
    signal_case(SIGINT);
    signal_case(SIGTERM);
    signal_case(SIGHUP);
    signal_case(SIGPIPE);
}

/* A signal the parent ignores (nohup) stays ignored. */
static void test_ignored_signal_stays_ignored(void **state)
{
    struct sigaction old, sa;
    (void)state;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_IGN;
    sigaction(SIGHUP, &sa, &old);
    eva_atomic_cleanup_on_signals();
    sigaction(SIGHUP, &old, &sa);
    assert_true(sa.sa_handler == SIG_IGN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_symlink_written_through, setup, teardown),
        cmocka_unit_test_setup_teardown(test_dangling_symlink_creates_target, setup, teardown),
        cmocka_unit_test_setup_teardown(test_device_written_in_place, setup, teardown),
        cmocka_unit_test_setup_teardown(test_name_of_250_bytes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_mode_kept, setup, teardown),
        cmocka_unit_test_setup_teardown(test_new_file_mode_follows_umask, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fifo_input_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_device_and_directory_inputs_refused, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_output_equal_to_input_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_two_outputs_one_file_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_output_checks, setup, teardown),
        cmocka_unit_test_setup_teardown(test_signal_removes_temporaries, setup, teardown),
        cmocka_unit_test(test_ignored_signal_stays_ignored),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

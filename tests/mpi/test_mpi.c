// msyn-mpi batch under mpirun -np 3 (make MPI=1 test-mpi): the same files as
// the serial msyn batch (timings aside) on two twin jobs and a malformed one;
// and with worker rank 1 killed (SIGKILL) while it runs a job, rank 0 reports
// the rank and the job, re-issues it, finishes with the same files as the
// serial run and does not hang. $MSYN and $MSYN_MPI name the binaries.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <signal.h>
#include <sys/wait.h>

#include "test_cli.h"
#include "batch_outputs.h"

static const char *mpi_bin(void)
{
    return getenv("MSYN_MPI") ? getenv("MSYN_MPI") : "build/msyn-mpi";
}

static int setup(void **state)
{
    if (test_cli_setup(state))
        return -1;
    if (test_cli_run("twin --seed 2 --out $D/tw2") || test_cli_run("twin --seed 3 --out $D/tw3"))
        return -1;
    char path[512];
    snprintf(path, sizeof path, "%s/jobs.json", test_dir);
    FILE *fp = fopen(path, "w");
    if (!fp)
        return -1;
    fputs("{\"defaults\": {\"passes\": 1},\n"
          " \"jobs\": [\n"
          "  {\"name\": \"s2\", \"target\": \"tw2/target.csv\", \"emg\": \"tw2/emg.csv\",\n"
          "   \"kinematics\": \"tw2/kinematics.csv\"},\n"
          "  {\"name\": \"broken\", \"target\": \"tw3/emg.csv\", \"emg\": \"tw3/emg.csv\"},\n"
          "  {\"name\": \"s3\", \"target\": \"tw3/target.csv\", \"emg\": \"tw3/emg.csv\",\n"
          "   \"kinematics\": \"tw3/kinematics.csv\"}]}\n", fp);
    fclose(fp);
    return test_cli_run("batch $D/jobs.json --out $D/serial --threads 1 --quiet") == 1 ? 0 : -1;
}

static int mpirun(const char *extra, const char *out, int background)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "mpirun --allow-run-as-root --oversubscribe %s -np 3 %s batch %s/jobs.json --out %s/%s"
             " > %s/%s.out 2> %s/%s.err%s", extra, mpi_bin(), test_dir, test_dir, out, test_dir,
             out, test_dir, out, background ? " &" : "");
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int file_has(const char *name, const char *text)
{
    char path[600], buf[16384] = "";
    snprintf(path, sizeof path, "%s/%s", test_dir, name);
    FILE *fp = fopen(path, "r");
    if (fp) {
        buf[fread(buf, 1, sizeof buf - 1, fp)] = '\0';
        fclose(fp);
    }
    if (!strstr(buf, text))
        fprintf(stderr, "%s was: %s\n", name, buf);
    return strstr(buf, text) != NULL;
}

static void test_mpi_same_as_serial(void **state)
{
    (void)state;
    assert_int_equal(mpirun("", "mpi", 0), 1); // the malformed job failed
    assert_true(file_has("mpi.err", "broken failed"));
    assert_true(file_has("mpi.err", "3 ranks (2 workers), 0 died"));
    char a[512], b[512];
    snprintf(a, sizeof a, "%s/serial", test_dir);
    snprintf(b, sizeof b, "%s/mpi", test_dir);
    expect_same_outputs(a, b, 0);
}

// The pid of the msyn-mpi process of MPI rank r writing into out, or -1.
static pid_t find_rank(int r, const char *out)
{
    DIR *d = opendir("/proc");
    pid_t found = -1;
    char want[64];
    snprintf(want, sizeof want, "OMPI_COMM_WORLD_RANK=%d", r);
    for (struct dirent *e; d && found < 0 && (e = readdir(d));) {
        if (e->d_name[0] < '0' || e->d_name[0] > '9')
            continue;
        char path[300], buf[65536];
        snprintf(path, sizeof path, "/proc/%s/cmdline", e->d_name);
        FILE *fp = fopen(path, "rb");
        if (!fp)
            continue;
        size_t n = fread(buf, 1, sizeof buf - 1, fp);
        fclose(fp);
        for (size_t i = 0; i < n; i++)
            buf[i] = buf[i] ? buf[i] : ' ';
        buf[n] = '\0';
        if (!strstr(buf, "msyn-mpi") || !strstr(buf, out) || strstr(buf, "mpirun"))
            continue;
        snprintf(path, sizeof path, "/proc/%s/environ", e->d_name);
        if (!(fp = fopen(path, "rb")))
            continue;
        n = fread(buf, 1, sizeof buf - 1, fp);
        fclose(fp);
        for (size_t i = 0; i < n; i += strlen(buf + i) + 1)
            if (!strcmp(buf + i, want))
                found = (pid_t)atoi(e->d_name);
    }
    if (d)
        closedir(d);
    return found;
}

static void test_mpi_dead_worker(void **state)
{
    (void)state;
    char out[512], done[600];
    snprintf(out, sizeof out, "%s/killed", test_dir);
    snprintf(done, sizeof done, "%s/killed.done", test_dir);
    char cmd[4096];
    // mpirun in the background; its status into killed.done when it ends
    snprintf(cmd, sizeof cmd,
             "(MSYN_MPI_DEAD_AFTER=5 mpirun --allow-run-as-root --oversubscribe --enable-recovery"
             " -np 3 %s batch %s/jobs.json --out %s > %s/killed.out 2> %s/killed.err;"
             " echo $? > %s.tmp && mv %s.tmp %s) &",
             mpi_bin(), test_dir, out, test_dir, test_dir, done, done, done);
    assert_int_equal(system(cmd), 0);
    pid_t pid = -1;
    for (int i = 0; i < 600 && pid < 0; i++) { // rank 1 up, and into its first job
        usleep(100000);
        pid = access(out, F_OK) == 0 ? find_rank(1, out) : -1;
    }
    assert_true(pid > 0);
    // rank 0 hands rank 1 its first job (s2, about 2 s) as soon as it has made
    // the output folder: 0.3 s in, rank 1 is inside that job
    usleep(300000);
    if (kill(pid, SIGKILL))
        fail_msg("rank 1 (pid %d) was gone before it could be killed", (int)pid);
    int i = 0;
    for (; i < 3000 && access(done, F_OK); i++) // 5 min at most: rank 0 must not hang
        usleep(100000);
    assert_int_equal(access(done, F_OK), 0);
    assert_true(file_has("killed.err", "MPI rank 1 died"));
    assert_true(file_has("killed.err", "running job"));
    assert_true(file_has("killed.err", "re-issued"));
    // mpirun --enable-recovery returns 0 whatever the ranks return: the
    // summary says the malformed job failed and nothing else
    assert_true(file_has("killed/summary.json", "\"n_failed\": 1"));
    char a[512];
    snprintf(a, sizeof a, "%s/serial", test_dir);
    expect_same_outputs(a, out, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mpi_same_as_serial),
        cmocka_unit_test(test_mpi_dead_worker),
    };
    return cmocka_run_group_tests(tests, setup, test_dir_teardown);
}

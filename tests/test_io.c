/* Output files fail cleanly: a missing directory and a directory in which
   files cannot be created are errors naming the file; a write that fails
   half-way (a full disk, simulated with RLIMIT_FSIZE) leaves neither a
   half file under the final name nor the temporary one, and an older file
   under that name survives intact. */
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>

static int file_exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

static void test_write_errors(void)
{
    unsigned char px[3 * 64 * 64];
    char msg[512];
    int rc;
    memset(px, 100, sizeof px);
    rc = rbc_write_png("build/no/such/dir/x.png", 64, 64, px, msg, sizeof msg);
    CHECK(rc == RBC_ERROR_IO && strstr(msg, "build/no/such/dir/x.png"), "missing dir: rc %d, %s", rc, msg);
    CHECK(!file_exists("build/no/such/dir/x.png"), "file under the final name");
    /* /proc refuses new files even to root */
    rc = rbc_write_png("/proc/rbc_test.png", 64, 64, px, msg, sizeof msg);
    CHECK(rc == RBC_ERROR_IO && strstr(msg, "/proc/rbc_test.png"), "read-only place: rc %d, %s", rc, msg);
    {
        /* full disk: an older good file must survive, nothing half-written */
        const char *path = "build/io_full.png";
        struct rlimit old, lim;
        unsigned char *big = (unsigned char *)malloc(3 * 512 * 512);
        unsigned k;
        FILE *fp;
        long size0;
        CHECK(rbc_write_png(path, 64, 64, px, msg, sizeof msg) == RBC_SUCCESS, "%s", msg);
        fp = fopen(path, "rb");
        fseek(fp, 0, SEEK_END);
        size0 = ftell(fp);
        fclose(fp);
        for (k = 0; k < 3u * 512 * 512; ++k) big[k] = (unsigned char)(k * 2654435761u >> 13); /* incompressible */
        getrlimit(RLIMIT_FSIZE, &old);
        lim = old;
        lim.rlim_cur = 4096;
        signal(SIGXFSZ, SIG_IGN);
        setrlimit(RLIMIT_FSIZE, &lim);
        rc = rbc_write_png(path, 512, 512, big, msg, sizeof msg);
        setrlimit(RLIMIT_FSIZE, &old);
        signal(SIGXFSZ, SIG_DFL);
        NOTE("full-disk write: %s", msg);
        CHECK(rc == RBC_ERROR_IO, "full disk not reported: rc %d", rc);
        CHECK(!file_exists("build/io_full.png.tmp"), "temporary file left behind");
        fp = fopen(path, "rb");
        CHECK(fp != NULL, "older file lost");
        if (fp) {
            fseek(fp, 0, SEEK_END);
            CHECK(ftell(fp) == size0, "older file changed: %ld vs %ld bytes", ftell(fp), size0);
            fclose(fp);
        }
        remove(path);
        free(big);
    }
}

#define IO_TESTS {"io: write errors are reported and lose nothing", test_write_errors},

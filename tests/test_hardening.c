/* irid: tests/test_hardening.c -- regressions of the hardening issue: each
 * input that crashed, hung, misled or leaked must now be refused cleanly
 * with a message that names the file (and line) and states the limit.  The
 * small inputs live in tests/fuzz/regress/<target>/ and are read from
 * there.  A watchdog (alarm) turns any hang back into a failure. */
#define _DEFAULT_SOURCE
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "base/fileutil.h"
#include "film/materials.h"
#include "film/stack.h"
#include "geom/patches.h"
#include "harness.h"
#include "io/image_exr.h"
#include "scene/env_map.h"
#include "scene/scene.h"

#ifndef IRID_READ_FILE_MAX /* (only to build this test against older trees) */
#define IRID_READ_FILE_MAX (256ull << 20)
#endif

static char tmpdir[256];
static char srcdir[1024];

static void regress(char *out, size_t cap, const char *target, const char *name)
{
    snprintf(out, cap, "%s/tests/fuzz/regress/%s/%s", srcdir, target, name);
}

static void put(const char *dir, const char *name, const char *text)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "wb");
    if (!f) {
        fprintf(stderr, "cannot write %s\n", p);
        exit(1);
    }
    fputs(text, f);
    fclose(f);
}

static void copy(const char *from, const char *dir, const char *name)
{
    char *text = NULL;
    irid_err err;
    if (irid_read_file(from, &text, NULL, &err) != 0) {
        fprintf(stderr, "%s\n", err.msg);
        exit(1);
    }
    put(dir, name, text);
    free(text);
}

static int printable(const char *s)
{
    for (; *s; s++)
        if ((unsigned char)*s < 0x20 && *s != '\n')
            return 0;
        else if ((unsigned char)*s >= 0x7f)
            return 0;
    return 1;
}

/* Entries of dir whose name contains ".tmp." */
static int temp_files(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        if (strstr(e->d_name, ".tmp."))
            n++;
    if (d)
        closedir(d);
    return n;
}

/* 1. the message of a malformed CSV row was formatted from the freed text */
static void t_csv_uaf(void)
{
    char src[1200], p[1024];
    regress(src, sizeof src, "material_csv", "uaf-one-malformed-row.csv");
    copy(src, tmpdir, "bad.csv");
    put(tmpdir, "uaf.json",
        "{\"ambient\": {\"n\": 1}, \"layers\": [{\"table\": \"bad.csv\", \"thickness_nm\": 100}],\n"
        " \"substrate\": {\"n\": 1.5}}\n");
    snprintf(p, sizeof p, "%s/uaf.json", tmpdir);
    irid_stack s;
    irid_err err;
    memset(&err, 0, sizeof err);
    int rc = irid_stack_load_located(p, &s, &err);
    CHECK(rc != 0, "a stack whose table holds just 'x' loaded");
    CHECK(strstr(err.msg, "bad.csv:1:1:") != NULL, "message names bad.csv:1:1: %s", err.msg);
    CHECK(printable(err.msg), "message has unprintable bytes (freed memory?): %s", err.msg);
    CHECK(strstr(err.msg, "wavelength_nm,n,k") != NULL, "message says what a row is: %s", err.msg);
}

/* 2. EXR headers are validated before allocating or dividing */
static void t_exr_headers(void)
{
    char p[1200];
    irid_exr_image img;
    irid_err err;
    regress(p, sizeof p, "env_exr", "tile-height-0.exr");
    CHECK(irid_exr_read(p, &img, &err) != 0, "tile height 0 read");
    CHECK(strstr(err.msg, "tile-height-0.exr") && strstr(err.msg, "x 0"),
          "tile-height-0: %s", err.msg);
    irid_env_map map;
    CHECK(irid_env_map_load(p, &map, &err) != 0, "tile height 0 env map loaded");

    struct rusage a, b;
    getrusage(RUSAGE_SELF, &a);
    regress(p, sizeof p, "env_exr", "huge-data-window.exr");
    CHECK(irid_exr_read(p, &img, &err) != 0, "huge data window read");
    getrusage(RUSAGE_SELF, &b);
    CHECK(strstr(err.msg, "200000 x 200000") && strstr(err.msg, "16384 x 16384"),
          "huge data window: the message states the limit: %s", err.msg);
    CHECK(b.ru_maxrss - a.ru_maxrss < 64 * 1024, "reading the header grew the RSS by %ld KB",
          b.ru_maxrss - a.ru_maxrss);
}

/* 3. a failing EXR write (full disk) returns, with no temporary file left */
static void t_exr_write_fails(void)
{
    enum { W = 64, H = 64 };
    static float rgba[W * H * 4];
    for (int i = 0; i < W * H * 4; i++)
        rgba[i] = (float)(i % 97) / 97.0f;
    char dir[512], p[1024];
    snprintf(dir, sizeof dir, "%s/exrfull", tmpdir);
    mkdir(dir, 0755);
    snprintf(p, sizeof p, "%s/out.exr", dir);
    const long long at[] = {0, 10, 200, 2000};
    for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
        irid_err err;
        irid_exr_box box = irid_exr_box_size(W, H);
        irid_exr_test_fail_after_bytes = at[i];
        alarm(30); /* the deadlock hung here */
        int rc = irid_exr_write_rgba_half(p, &box, &box, rgba, &err);
        alarm(0);
        irid_exr_test_fail_after_bytes = -1;
        CHECK(rc != 0, "write failing at byte %lld succeeded", at[i]);
        CHECK(rc != 0 && strstr(err.msg, "out.exr") != NULL, "message names the file: %s", err.msg);
        CHECK(temp_files(dir) == 0, "failing at byte %lld left a temporary file", at[i]);
        CHECK(access(p, F_OK) != 0, "failing at byte %lld left %s", at[i], p);
    }
    irid_err err;
    irid_exr_box box = irid_exr_box_size(W, H);
    CHECK(irid_exr_write_rgba_half(p, &box, &box, rgba, &err) == 0, "write without the hook: %s",
          err.msg);
    struct stat st;
    CHECK(stat(p, &st) == 0 && (st.st_mode & 0777) == (0644 & ~(mode_t)022 & 0777),
          "written EXR has mode %o (0644 expected under umask 022)", (unsigned)(st.st_mode & 0777));
    CHECK(temp_files(dir) == 0, "a successful write left a temporary file");
}

/* 4. nested repeats are counted before they are expanded */
static void t_repeats(void)
{
    char p[1200];
    irid_stack s;
    irid_err err;
    regress(p, sizeof p, "stack", "nested-empty-repeats.json");
    alarm(30);
    int rc = irid_stack_load_located(p, &s, &err);
    alarm(0);
    CHECK(rc == 0 && irid_stack_layers(&s) == 0, "nested empty repeats: %s", rc ? err.msg : "");
    if (rc == 0)
        irid_stack_free(&s);
    regress(p, sizeof p, "stack", "nested-repeats-over-cap.json");
    alarm(30);
    rc = irid_stack_load_located(p, &s, &err);
    alarm(0);
    CHECK(rc != 0 && strstr(err.msg, "4096") && strstr(err.msg, "expands"),
          "nested repeats over the cap: %s", rc ? err.msg : "loaded");
    /* a repeat group still expands to its copies */
    rc = irid_stack_parse("{\"ambient\": {\"n\": 1}, \"layers\": [{\"repeat\": 3, \"layers\": [\n"
                          "  {\"n\": 1.4, \"thickness_nm\": 10}, {\"repeat\": 2, \"layers\": [\n"
                          "  {\"n\": 1.6, \"thickness_nm\": 20}]}]}], \"substrate\": {\"n\": 1.5}}",
                          "rep", &s, &err);
    CHECK(rc == 0 && irid_stack_layers(&s) == 9, "3 x (1 + 2) layers: %d", rc ? -1 : irid_stack_layers(&s));
    if (rc == 0) {
        CHECK(s.media[1].d_nm == 10 && s.media[2].d_nm == 20 && s.media[3].d_nm == 20 &&
                  s.media[4].d_nm == 10 && s.media[9].d_nm == 20,
              "repeat order");
        irid_stack_free(&s);
    }
}

/* 7. two tables with one file name in different folders are two materials */
static void t_table_paths(void)
{
    char a[512], b[512], p[1024];
    snprintf(a, sizeof a, "%s/a", tmpdir);
    snprintf(b, sizeof b, "%s/b", tmpdir);
    mkdir(a, 0755);
    mkdir(b, 0755);
    put(a, "n.csv", "400,1.3,0\n800,1.3,0\n");
    put(b, "n.csv", "400,2.1,0\n800,2.1,0\n");
    put(tmpdir, "two.json",
        "{\"ambient\": {\"n\": 1}, \"layers\": [{\"table\": \"a/n.csv\", \"thickness_nm\": 100},\n"
        " {\"table\": \"b/n.csv\", \"thickness_nm\": 100}, {\"table\": \"a/../a/n.csv\", \"thickness_nm\": 1}],\n"
        " \"substrate\": {\"n\": 1.5}}\n");
    snprintf(p, sizeof p, "%s/two.json", tmpdir);
    irid_stack s;
    irid_err err;
    if (!CHECK(irid_stack_load_located(p, &s, &err) == 0, "two tables: %s", err.msg))
        return;
    double n1, n2, n3, k;
    irid_stack_nk(&s, 1, 550, &n1, &k, NULL);
    irid_stack_nk(&s, 2, 550, &n2, &k, NULL);
    irid_stack_nk(&s, 3, 550, &n3, &k, NULL);
    CHECK(fabs(n1 - 1.3) < 1e-12 && fabs(n2 - 2.1) < 1e-12, "a/n.csv n %g, b/n.csv n %g", n1, n2);
    CHECK(s.media[1].material == s.media[3].material && fabs(n3 - 1.3) < 1e-12,
          "the same file by two paths is one material");
    irid_stack_free(&s);
}

/* 8. nan, inf and absurd values are refused at load, with the range */
static void t_ranges(void)
{
    static const char *const csv[][2] = {{"nan-n.csv", ":3: n is nan"},
                                         {"inf-k.csv", ":2: k is inf"},
                                         {"huge-n.csv", ":2: n = 1e+300 is outside the allowed range (0, 100]"}};
    char p[1200];
    for (int i = 0; i < 3; i++) {
        irid_material m;
        irid_err err;
        regress(p, sizeof p, "material_csv", csv[i][0]);
        int rc = irid_material_load_csv(p, &m, &err);
        CHECK(rc != 0 && strstr(err.msg, csv[i][0]) && strstr(err.msg, csv[i][1]),
              "%s: %s", csv[i][0], rc ? err.msg : "loaded");
        if (rc == 0)
            irid_material_free(&m);
    }
    irid_stack s;
    irid_err err;
    regress(p, sizeof p, "stack", "thickness-1e300.json");
    int rc = irid_stack_load_located(p, &s, &err);
    CHECK(rc != 0 && strstr(err.msg, "thickness-1e300.json:1:") && strstr(err.msg, "thickness_nm") &&
              strstr(err.msg, "[0, 1e+06] nm"),
          "thickness 1e300: %s", rc ? err.msg : "loaded");
    rc = irid_stack_parse("{\"ambient\": {\"n\": 1}, \"layers\": [{\"n\": 1e300, \"thickness_nm\": 1}],"
                          " \"substrate\": {\"n\": 1.5}}", "n.json", &s, &err);
    CHECK(rc != 0 && strstr(err.msg, "(0, 100]"), "n 1e300: %s", rc ? err.msg : "loaded");
    rc = irid_stack_parse("{\"ambient\": {\"n\": 1}, \"layers\": [{\"n\": 1.5, \"k\": 1e300, \"thickness_nm\": 1}],"
                          " \"substrate\": {\"n\": 1.5}}", "k.json", &s, &err);
    CHECK(rc != 0 && strstr(err.msg, "[0, 100]"), "k 1e300: %s", rc ? err.msg : "loaded");
}

/* 9. no message quotes a file the scene names */
static void t_no_echo(void)
{
    char p[1024];
    put(tmpdir, "secret.json", "SECRET-TOKEN-1234 is not JSON\n");
    put(tmpdir, "secret.bpt", "SECRET-TOKEN-1234\n");
    put(tmpdir, "secret.csv", "SECRET-TOKEN-1234\n");
    static const char *const refs[] = {
        "\"patches\": \"secret.bpt\", \"material\": {\"stack\": \"preset:nacre\"}",
        "\"patches\": \"secret.json\", \"material\": {\"stack\": \"preset:nacre\"}",
        "\"patches\": \"synth:bowl\", \"material\": {\"stack\": \"secret.json\"}",
        "\"patches\": \"synth:bowl\", \"material\": {\"stack\": {\"ambient\": {\"n\": 1}, "
        "\"layers\": [{\"table\": \"secret.csv\", \"thickness_nm\": 10}], \"substrate\": {\"n\": 1.5}}}",
    };
    for (int i = 0; i < 4; i++) {
        char text[1024];
        snprintf(text, sizeof text, "{\"objects\": [{%s}]}\n", refs[i]);
        put(tmpdir, "echo.json", text);
        snprintf(p, sizeof p, "%s/echo.json", tmpdir);
        irid_scene sc;
        irid_err err;
        int rc = irid_scene_load(p, &sc, &err);
        if (rc == 0) {
            irid_patch_model m;
            rc = irid_scene_object_patches(&sc, 0, &m, &err);
            if (rc == 0)
                irid_patches_free(&m);
            irid_scene_free(&sc);
        }
        CHECK(rc != 0 && !strstr(err.msg, "SECRET"), "scene %d quotes the file: %s", i,
              rc ? err.msg : "loaded");
    }
    /* the scene's own text: a short escaped excerpt at most */
    put(tmpdir, "own.json", "{\"objects\": [SECRET-TOKEN-1234567890-and-more\x01]}\n");
    snprintf(p, sizeof p, "%s/own.json", tmpdir);
    irid_scene sc;
    irid_err err;
    CHECK(irid_scene_load(p, &sc, &err) != 0 && strstr(err.msg, "own.json:1:") &&
              !strstr(err.msg, "1234567890") && printable(err.msg),
          "own file: %s", err.msg);
}

/* 10. FIFOs, devices and oversized files are refused without reading */
static void t_special_files(void)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/fifo.json", tmpdir);
    CHECK(mkfifo(p, 0644) == 0, "mkfifo: %s", strerror(errno));
    char *text = NULL;
    irid_err err;
    alarm(30);
    int rc = irid_read_file(p, &text, NULL, &err);
    CHECK(rc != 0 && strstr(err.msg, "fifo.json") && strstr(err.msg, "regular"), "FIFO: %s",
          rc ? err.msg : "read");
    irid_scene sc;
    rc = irid_scene_load(p, &sc, &err);
    CHECK(rc != 0, "a FIFO scene loaded");
    rc = irid_read_file("/dev/zero", &text, NULL, &err);
    CHECK(rc != 0 && strstr(err.msg, "regular"), "/dev/zero: %s", rc ? err.msg : "read");
    irid_patch_model m;
    snprintf(p, sizeof p, "%s/fifo.bpt", tmpdir);
    mkfifo(p, 0644);
    rc = irid_patches_load(p, &m, &err);
    CHECK(rc != 0, "a FIFO .bpt loaded");
    alarm(0);
    snprintf(p, sizeof p, "%s/big.json", tmpdir);
    FILE *f = fopen(p, "wb");
    if (f) {
        fclose(f);
        CHECK(truncate(p, (off_t)IRID_READ_FILE_MAX + 1) == 0, "truncate");
        rc = irid_read_file(p, &text, NULL, &err);
        CHECK(rc != 0 && strstr(err.msg, "256 MiB"), "oversized: %s", rc ? err.msg : "read");
        if (rc == 0)
            free(text);
        unlink(p);
    }
}

/* 13. a .bpt line over 511 characters is an error, not cut */
static void t_bpt_long_line(void)
{
    char p[1200];
    regress(p, sizeof p, "bpt", "line-over-511.bpt");
    irid_patch_model m;
    irid_err err;
    int rc = irid_patches_load(p, &m, &err);
    CHECK(rc != 0 && strstr(err.msg, "line-over-511.bpt:3:") && strstr(err.msg, "511"),
          "long .bpt line: %s", rc ? err.msg : "loaded");
    if (rc == 0)
        irid_patches_free(&m);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0); /* a watchdog kill keeps what was printed */
    setvbuf(stderr, NULL, _IONBF, 0);
    const char *s = getenv("IRID_SOURCE_DIR");
    snprintf(srcdir, sizeof srcdir, "%s", s ? s : ".");
    snprintf(tmpdir, sizeof tmpdir, "/tmp/irid-hardening-XXXXXX");
    if (!mkdtemp(tmpdir)) {
        perror("mkdtemp");
        return 1;
    }
    umask(022);
    t_csv_uaf();
    t_exr_headers();
    t_exr_write_fails();
    t_repeats();
    t_table_paths();
    t_ranges();
    t_no_echo();
    t_special_files();
    t_bpt_long_line();
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", tmpdir);
    return th_finish("test_hardening");
}

/* irid: test_runtime -- the OpenCL runtime layer: error names, device
 * selection, #include flattening, build logs that name file and line, the
 * persistent kernel cache across processes, profiling. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cl/cl_errors.h"
#include "base/fileutil.h"
#include "harness.h"
#include "cl/kernel_source.h"

static char tmpdir[256];

static void put(const char *name, const char *text)
{
    char path[512];
    irid_err err;
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    if (irid_write_file_atomic(path, text, strlen(text), &err) != 0) {
        fprintf(stderr, "FAIL: %s\n", err.msg);
        exit(1);
    }
}

/* Child process: build with a fresh cache; exit 10 on a compile, 11 on a hit. */
static int cache_child(const char *cache, const char *probe)
{
    setenv("IRID_CACHE_DIR", cache, 1);
    unsetenv("POCL_CACHE_DIR");
    th_pocl_cache_env(); /* PoCL's cache below the fresh one, as the CLI would */
    irid_cl cl;
    irid_err err;
    if (irid_cl_open(&cl, -1, &err) != 0) {
        fprintf(stderr, "child: %s\n", err.msg);
        _exit(1);
    }
    char opts[128];
    snprintf(opts, sizeof opts, "-DIRID_WIDTH=4 -DIRID_CACHE_PROBE=%s", probe);
    irid_program p;
    if (irid_program_build(&cl, "complex_selftest.cl", opts, &p, &err) != 0) {
        fprintf(stderr, "child: %s\n", err.msg);
        _exit(1);
    }
    printf("  build %s in %.1f ms\n", p.from_cache ? "from cache" : "from source", p.build_ms);
    fflush(stdout);
    int code = p.from_cache ? 11 : 10;
    irid_program_release(&p);
    irid_cl_close(&cl);
    _exit(code);
}

static int run_child(const char *cache, const char *probe)
{
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0)
        cache_child(cache, probe);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int main(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/irid-test-runtime-%ld", (long)getpid());
    irid_err err;
    if (irid_mkdirs(tmpdir, &err) != 0) {
        fprintf(stderr, "FAIL: %s\n", err.msg);
        return 1;
    }

    /* 1. Persistent cache, across processes (before this process touches
     *    OpenCL, so fork is safe). */
    char cache[512], probe[64];
    snprintf(cache, sizeof cache, "%s/cache", tmpdir);
    snprintf(probe, sizeof probe, "%ld", (long)getpid());
    printf("kernel cache in %s:\n", cache);
    int first = run_child(cache, probe);
    int second = run_child(cache, probe);
    CHECK(first == 10, "first run compiles from source (child exit %d)", first);
    CHECK(second == 11, "second run loads the cached binary, no recompile (child exit %d)", second);

    /* 2. Error names. */
    CHECK(strcmp(irid_cl_error_name(CL_OUT_OF_RESOURCES), "CL_OUT_OF_RESOURCES") == 0,
          "CL_OUT_OF_RESOURCES by name");
    CHECK(strcmp(irid_cl_error_name(CL_INVALID_KERNEL_NAME), "CL_INVALID_KERNEL_NAME") == 0,
          "CL_INVALID_KERNEL_NAME by name");
    irid_cl_fail(&err, "clEnqueueNDRangeKernel(q, k, 1, ...)", CL_INVALID_WORK_GROUP_SIZE);
    CHECK(strstr(err.msg, "clEnqueueNDRangeKernel failed: CL_INVALID_WORK_GROUP_SIZE (-54)") != NULL,
          "irid_cl_fail names the call and the code: '%s'", err.msg);

    /* 3. Device selection. */
    irid_cl bad;
    setenv("IRID_DEVICE", "99", 1);
    int rc = irid_cl_open(&bad, -1, &err);
    CHECK(rc != 0 && strstr(err.msg, "valid range is 0..") != NULL,
          "IRID_DEVICE=99 is refused with the valid range: '%s'", rc ? err.msg : "opened");
    setenv("IRID_DEVICE", "gpu", 1);
    rc = irid_cl_open(&bad, -1, &err);
    CHECK(rc != 0 && strstr(err.msg, "not a device number") != NULL,
          "IRID_DEVICE=gpu is refused: '%s'", rc ? err.msg : "opened");
    unsetenv("IRID_DEVICE");
    rc = irid_cl_open(&bad, 99, &err);
    CHECK(rc != 0 && strstr(err.msg, "--device selects device 99") != NULL,
          "--device 99 is refused: '%s'", rc ? err.msg : "opened");

    /* 4. Flattening of #include with #line markers. */
    put("a.cl", "// a\n#include \"b.h\"\nint a_after;\n");
    put("b.h", "#include \"c.h\"\nint b;\n#include \"c.h\"\n");
    put("c.h", "int c;\n");
    char *flat = NULL;
    rc = irid_flatten_source("a.cl", irid_source_load_dir, tmpdir, &flat, &err);
    CHECK(rc == 0, "flatten a.cl: %s", rc ? err.msg : "");
    if (rc == 0) {
        const char *want = "#line 1 \"a.cl\"\n// a\n#line 1 \"b.h\"\n#line 1 \"c.h\"\nint c;\n"
                           "#line 2 \"b.h\"\nint b;\n#line 4 \"b.h\"\n#line 3 \"a.cl\"\n"
                           "int a_after;\n";
        CHECK(strcmp(flat, want) == 0, "flattened text with #line markers, each file once:\n%s",
              flat);
        free(flat);
    }
    put("d.cl", "int d;\n#include \"missing.h\"\n");
    rc = irid_flatten_source("d.cl", irid_source_load_dir, tmpdir, &flat, &err);
    CHECK(rc != 0 && strstr(err.msg, "d.cl:2") && strstr(err.msg, "missing.h"),
          "a missing include names the including file and line: '%s'", rc ? err.msg : "ok");

    /* From here on the device is needed; no device is a failure. */
    irid_cl cl;
    th_open(&cl);

    /* 5. A deliberately broken kernel: the error names file and line. */
    put("broken.cl", "/* line 1 */\n__kernel void k(__global float *x)\n{\n"
                     "    x[0] = this_is_not_declared;\n}\n");
    put("bad.h", "/* line 1 */\nfloat f(void) { return undeclared_in_header; }\n");
    put("broken_inc.cl", "#include \"bad.h\"\n__kernel void k(__global float *x) { x[0] = f(); }\n");
    snprintf(cl.kernel_dir, sizeof cl.kernel_dir, "%s", tmpdir);
    irid_program p;
    rc = irid_program_build(&cl, "broken.cl", "", &p, &err);
    CHECK(rc != 0 && strstr(err.msg, "CL_BUILD_PROGRAM_FAILURE") && strstr(err.msg, "broken.cl:4"),
          "a compile error in broken.cl names broken.cl:4:\n%s", rc ? err.msg : "built");
    rc = irid_program_build(&cl, "broken_inc.cl", "", &p, &err);
    CHECK(rc != 0 && strstr(err.msg, "bad.h:2"), "a compile error in a header names bad.h:2:\n%s",
          rc ? err.msg : "built");
    cl.kernel_dir[0] = '\0';

    /* 6. A failing OpenCL call is reported by name; profiling works. */
    th_build(&cl, "complex_selftest.cl", "-DIRID_WIDTH=1", &p);
    float a[4] = {1, 2, 3, 4}, o[44];
    int n = 4;
    size_t fb = sizeof a;
    irid_arg args[] = {IRID_IN(a, fb),  IRID_IN(a, fb),       IRID_IN(a, fb),
                       IRID_IN(a, fb),  IRID_OUT(o, sizeof o), IRID_VALUE(&n)};
    rc = irid_launch(&cl, p.program, "no_such_kernel", 4, args, 6, NULL, &err);
    CHECK(rc != 0 && strstr(err.msg, "clCreateKernel failed: CL_INVALID_KERNEL_NAME"),
          "a bad kernel name is reported by call and name: '%s'", rc ? err.msg : "ran");
    double ms = -1;
    rc = irid_launch(&cl, p.program, "complex_ops", 4, args, 6, &ms, &err);
    CHECK(rc == 0, "complex_ops ran: %s", rc ? err.msg : "");
    CHECK(ms >= 0.0, "kernel time from profiling events (%.4f ms)", ms);
    CHECK(o[0] == 0.0f && o[4] == 2.0f, "mul(1+1i, 1+1i) = 2i (got %g%+gi)", o[0], o[4]);
    irid_program_release(&p);
    irid_cl_close(&cl);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0)
        printf("note: could not remove %s\n", tmpdir);
    return th_finish("test_runtime");
}

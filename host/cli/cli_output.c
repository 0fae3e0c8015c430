/* irid: cli_output.c */
#include "cli_output.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileutil.h"

void irid_cli_csv_usage(FILE *f, const char *head, const char *extra)
{
    fprintf(f, "%s"
               "  --reference  host double reference instead of the float kernel\n"
               "  --brute      test every patch instead of traversing the BVH\n"
               "%s"
               "  --output F   write the CSV to F (atomically) instead of stdout\n",
            head, extra);
}

int irid_cli_csv_parse(const char *cmd, int argc, char **argv, int with_tmin, void (*usage)(FILE *),
                       irid_cli_csv_args *a)
{
    int npaths = 0;
    a->paths[0] = a->paths[1] = NULL;
    a->output = NULL;
    a->reference = a->brute = 0;
    a->tmin = 0.0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--reference") == 0) {
            a->reference = 1;
        } else if (strcmp(argv[i], "--brute") == 0) {
            a->brute = 1;
        } else if (with_tmin && strcmp(argv[i], "--tmin") == 0 && i + 1 < argc) {
            char *end;
            a->tmin = strtod(argv[++i], &end);
            if (*end || !(a->tmin >= 0) || a->tmin > 1e30) {
                fprintf(stderr, "irid %s: --tmin '%s' is not a number >= 0\n", cmd, argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--output") == 0 && i + 1 < argc) {
            a->output = argv[++i];
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1] == '-') {
            fprintf(stderr, "irid %s: unknown option '%s'\n", cmd, argv[i]);
            usage(stderr);
            return 2;
        } else if (npaths < 2) {
            a->paths[npaths++] = argv[i];
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (npaths != 2) {
        usage(stderr);
        return 2;
    }
    return -1;
}

int irid_cli_write_output(const char *cmd, const irid_strbuf *sb, const char *path)
{
    if (sb->oom) {
        fprintf(stderr, "irid %s: out of memory for the output\n", cmd);
        return -1;
    }
    if (path) {
        irid_err err;
        if (irid_write_file_atomic(path, sb->data, sb->len, &err) != 0) {
            fprintf(stderr, "irid %s: %s\n", cmd, err.msg);
            return -1;
        }
    } else if (fwrite(sb->data, 1, sb->len, stdout) != sb->len || fflush(stdout) != 0) {
        fprintf(stderr, "irid %s: cannot write the output\n", cmd);
        return -1;
    }
    return 0;
}

static void *alloc_rows(int n, size_t per_row)
{
    return malloc(per_row * (size_t)(n ? n : 1));
}

int irid_cli_csv_start(irid_cli_csv_job *j, const char *cmd, const irid_cli *cli, int argc, char **argv,
                       int with_tmin, void (*usage)(FILE *), int cols, const char *header, int out_floats,
                       int out_ints)
{
    memset(j, 0, sizeof *j);
    j->cmd = cmd;
    j->cols = cols;
    irid_sb_init(&j->sb);
    int rc = irid_cli_csv_parse(cmd, argc, argv, with_tmin, usage, &j->args);
    if (rc >= 0)
        return rc;
    irid_err err;
    if (irid_patches_load(j->args.paths[0], &j->m, &err) != 0) {
        fprintf(stderr, "irid %s: %s\n", cmd, err.msg);
        return 1;
    }
    j->have_m = 1;
    if (irid_read_csv_rows(j->args.paths[1], cols, &j->rows, &j->n, &err) != 0) {
        fprintf(stderr, "irid %s: %s\n", cmd, err.msg);
        return irid_cli_csv_finish(j, 0);
    }
    irid_sb_puts(&j->sb, header);
    if (j->args.reference)
        return -1;
    if (irid_cl_open(&j->cl, cli->device, &err) != 0) {
        fprintf(stderr, "irid %s: %s\n", cmd, err.msg);
        return irid_cli_csv_finish(j, 0);
    }
    j->have_cl = 1;
    j->cl.verbose = cli->verbose;
    irid_bz_options opt = irid_bz_options_default();
    opt.brute = j->args.brute;
    if (irid_bz_scene_open(&j->cl, &j->m, &opt, &j->scene, &err) != 0) {
        fprintf(stderr, "irid %s: %s: %s\n", cmd, j->args.paths[0], err.msg);
        return irid_cli_csv_finish(j, 0);
    }
    j->have_scene = 1;
    j->in = alloc_rows(j->n, sizeof(float) * (size_t)cols);
    j->outf = alloc_rows(j->n, sizeof(float) * (size_t)out_floats);
    j->outi = alloc_rows(j->n, sizeof(int) * (size_t)out_ints);
    if (!j->in || !j->outf || !j->outi) {
        fprintf(stderr, "irid %s: out of memory for %d rows\n", cmd, j->n);
        return irid_cli_csv_finish(j, 0);
    }
    for (int k = 0; k < cols * j->n; k++)
        j->in[k] = (float)j->rows[k];
    return -1;
}

int irid_cli_csv_finish(irid_cli_csv_job *j, int ok)
{
    int status = ok && irid_cli_write_output(j->cmd, &j->sb, j->args.output) == 0 ? 0 : 1;
    if (j->have_scene)
        irid_bz_scene_close(&j->scene);
    if (j->have_cl)
        irid_cl_close(&j->cl);
    irid_sb_free(&j->sb);
    free(j->in);
    free(j->outf);
    free(j->outi);
    free(j->rows);
    if (j->have_m)
        irid_patches_free(&j->m);
    return status;
}

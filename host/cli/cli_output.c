/* irid: cli_output.c */
#include "cli_output.h"

#include <stdio.h>

#include "base/fileutil.h"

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

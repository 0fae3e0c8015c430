/* irid: cli_output.h -- how the CSV-producing subcommands hand over their
 * output: atomically to --output FILE, or to stdout. */
#ifndef IRID_CLI_OUTPUT_H
#define IRID_CLI_OUTPUT_H

#include "base/strbuf.h"

/* Write sb to `path` (atomically) or, when path is NULL, to stdout.  On
 * failure prints "irid CMD: ..." to stderr and returns -1. */
int irid_cli_write_output(const char *cmd, const irid_strbuf *sb, const char *path);

#endif

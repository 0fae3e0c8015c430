/* irid: cmd_devices.c -- `irid devices`: list the OpenCL devices. */
#include <stdio.h>

#include "cl/cl_runtime.h"
#include "cli.h"

int irid_cmd_devices(const irid_cli *cli, int argc, char **argv)
{
    (void)argv;
    if (argc > 1) {
        fprintf(stderr, "usage: irid devices\n");
        return 2;
    }
    irid_err err;
    if (irid_cl_list_devices(stdout, &err) != 0) {
        fprintf(stderr, "irid: %s\n", err.msg);
        return 1;
    }
    /* Validate the selection the other commands would use. */
    irid_cl cl;
    if (irid_cl_open(&cl, cli->device, &err) != 0) {
        fprintf(stderr, "irid: %s\n", err.msg);
        return 1;
    }
    printf("selected: %d (%s)\n", cl.device_index, cl.device_name);
    irid_cl_close(&cl);
    return 0;
}

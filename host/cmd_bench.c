/* irid: cmd_bench.c -- `irid bench NAME ...`: dispatch to one benchmark.
 * Benchmarks print one line of key=value pairs; they are not tests. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

int irid_cmd_bench(const irid_cli *cli, int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "film") == 0)
        return irid_bench_film(cli, argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "distance") == 0)
        return irid_bench_distance(cli, argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "render") == 0)
        return irid_bench_render(cli, argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "distance-native") == 0)
        return irid_bench_distance_native(cli, argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "stability") == 0)
        return irid_bench_stability(cli, argc - 1, argv + 1);
    fprintf(stderr, "usage: irid bench film STACK.json|--preset NAME [--seconds S] [...]\n"
                    "       irid bench distance PATCHES [--points N] [--seconds S]\n"
                    "       irid bench render SCENE.json [--width W] [--height H] [--ref-spp N]\n"
                    "       irid bench distance-native PATCHES [--points N] [--seconds S]\n"
                    "       irid bench stability\n");
    return 2;
}

/* irid: fuzz_env_exr.c -- libFuzzer target: a lat-long environment map
 * (irid_env_map_load: OpenEXR through irid_exr_read_rgba, then the
 * uplift).  The reader takes a path, so the input goes to a file in
 * /dev/shm first. */
#include "fuzz_util.h"

#include "scene/env_map.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fuzz_write_file(data, size, ".exr", path, sizeof path);
    irid_env_map map;
    irid_err err;
    memset(&map, 0, sizeof map);
    if (irid_env_map_load(path, &map, &err) == 0)
        irid_env_map_free(&map);
    unlink(path);
    return 0;
}

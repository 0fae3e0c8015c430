/* irid: fuzz_material_csv.c -- libFuzzer target: a tabulated material CSV
 * (irid_material_load_csv, which reads a path: the input goes to a file in
 * /dev/shm first), then n, k across its range. */
#include "fuzz_util.h"

#include "film/materials.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fuzz_write_file(data, size, ".csv", path, sizeof path);
    irid_material m;
    irid_err err;
    if (irid_material_load_csv(path, &m, &err) == 0) {
        for (int i = 0; i <= 8; i++) {
            double n, k, l = m.lmin + (m.lmax - m.lmin) * i / 8.0;
            (void)irid_material_nk(&m, l, &n, &k, &err);
        }
        irid_material_free(&m);
    }
    unlink(path);
    return 0;
}

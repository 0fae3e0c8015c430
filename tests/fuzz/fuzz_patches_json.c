/* irid: fuzz_patches_json.c -- libFuzzer target: a JSON patch file
 * (irid_patches_parse_json), then its device buffers. */
#include "fuzz_util.h"

#include "fuzz_patches_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_cstr(data, size);
    irid_patch_model m;
    irid_err err;
    irid_patches_init(&m);
    if (irid_patches_parse_json(text, "fuzz.json", &m, &err) == 0)
        fuzz_use_patches(&m);
    irid_patches_free(&m);
    free(text);
    return 0;
}

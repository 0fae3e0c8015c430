/* irid: fuzz_modulation.c -- libFuzzer target: a modulation chain (JSON
 * through jansson, then irid_mod_parse), then everything a parsed chain
 * offers: evaluation, the emitted OpenCL C, slopes and ranges. */
#include "fuzz_util.h"

#include <jansson.h>

#include "scene/modulation.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    json_error_t jerr;
    json_t *root = json_loadb((const char *)data, size, JSON_DECODE_ANY, &jerr);
    if (!root)
        return 0;
    irid_mod_chain *c = NULL;
    irid_err err;
    if (irid_mod_parse(root, "fuzz.json", "chain", &c, &err) == 0) {
        static const double xs[3][3] = {{0, 0, 0}, {0.3, -1.7, 12.5}, {1e3, 1e-3, -40}};
        for (int i = 0; i < 3; i++)
            (void)irid_mod_eval(c, 100.0 * i, xs[i], 0.25 * i, 1.0 - 0.25 * i);
        irid_strbuf sb;
        irid_sb_init(&sb);
        (void)irid_mod_emit(c, "fuzz_chain", &sb, &err);
        irid_sb_free(&sb);
        for (int w = IRID_MOD_WRT_X; w <= IRID_MOD_WRT_IN; w++) {
            (void)irid_mod_lipschitz(c, w);
            (void)irid_mod_lipschitz_range(c, w, 0, 1);
        }
        double lo, hi;
        irid_mod_range(c, 0, 1, &lo, &hi);
        irid_mod_range(c, 100, 400, &lo, &hi);
        (void)irid_mod_uses(c);
        (void)irid_mod_steps(c);
        irid_mod_free(c);
    }
    json_decref(root);
    return 0;
}

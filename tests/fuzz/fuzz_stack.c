/* irid: fuzz_stack.c -- libFuzzer target: a film stack in JSON
 * (irid_stack_parse), then its physics check over 380-780 nm. */
#include "fuzz_util.h"

#include "film/stack.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_cstr(data, size);
    irid_stack st;
    irid_err err;
    if (irid_stack_parse(text, "fuzz.json", &st, &err) == 0) {
        (void)irid_stack_validate(&st, 380, 780, &err);
        (void)irid_stack_absorbs(&st, 380, 780);
        irid_stack_free(&st);
    }
    free(text);
    return 0;
}

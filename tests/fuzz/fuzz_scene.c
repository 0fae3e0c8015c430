/* irid: fuzz_scene.c -- libFuzzer target: a scene file (irid_scene_parse),
 * then validation and the inline patch sets.  Relative paths in the scene
 * resolve against the repository's scenes/ folder, as for its own scenes. */
#include "fuzz_util.h"

#include "scene/scene.h"

#ifndef IRID_FUZZ_SCENE_DIR
#define IRID_FUZZ_SCENE_DIR "scenes"
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_cstr(data, size);
    irid_scene sc;
    irid_err err;
    if (irid_scene_parse(text, "fuzz.json", IRID_FUZZ_SCENE_DIR, &sc, &err) == 0) {
        (void)irid_scene_validate(&sc, &err);
        for (int i = 0; i < sc.nobjects; i++) {
            if (!sc.objects[i].patches_inline)
                continue; /* files: the .bpt and JSON patch targets read those */
            irid_patch_model m;
            if (irid_scene_object_patches(&sc, i, &m, &err) == 0)
                irid_patches_free(&m);
        }
    }
    irid_scene_free(&sc);
    free(text);
    return 0;
}

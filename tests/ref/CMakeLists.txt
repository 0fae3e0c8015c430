# irid_testref: the independent references that the tests and the stability
# benchmark (irid-bench stability) share, once: the golden film data reader,
# the host-double image predictions, the thin-film grids and analytic
# Fresnel/Airy cases, the Bezier model loader and hit comparisons, scratch
# file checks, the test generators (rng.h) and where the test data is.
add_library(irid_testref STATIC film_golden.c render_predict.c film_cases.c bezier_models.c scratch_files.c
                                data_dir.c)
target_include_directories(irid_testref PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(irid_testref PUBLIC irid::irid)
# The absolute tests/data path: the default of ref_data_dir, so that
# irid-bench stability needs no environment (IRID_SOURCE_DIR and --data
# still override it).
target_compile_definitions(irid_testref PRIVATE IRID_TESTREF_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

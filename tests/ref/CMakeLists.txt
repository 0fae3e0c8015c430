# irid_testref: the independent references that the tests and the stability
# benchmark (irid-bench stability) share, once: the golden film data reader
# and the host-double image predictions.
add_library(irid_testref STATIC film_golden.c render_predict.c)
target_include_directories(irid_testref PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(irid_testref PUBLIC irid::irid)

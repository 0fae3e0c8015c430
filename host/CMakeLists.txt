# The library `irid` (alias irid::irid) and the `irid` CLI.  Every source is
# listed here by layer: a new file joins a target only when it is named.
set(IRID_GEN ${CMAKE_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${IRID_GEN})

# --- kernels embedded in the library ------------------------------------------
# irid_embed flattens every kernel entry point (resolving #include between
# kernel headers, with #line markers) into C arrays.
set(IRID_KERNEL_DIR ${PROJECT_SOURCE_DIR}/kernels)
set(IRID_KERNEL_ENTRIES
  bezier_distance.cl bezier_intersect.cl complex_selftest.cl film.cl
  modulate_selftest.cl render.cl)
set(IRID_KERNEL_HEADERS
  bezier.h bezier_clip.h bezier_distance.h bezier_intersect.h bvh.h compat.h cplx.h
  env_uplift.h film.h modulate.h noise.h patch_layout.h render_buffers.h render_layout.h rng.h
  sky.h spectrum_kinds.h)
list(TRANSFORM IRID_KERNEL_ENTRIES PREPEND ${IRID_KERNEL_DIR}/)
list(TRANSFORM IRID_KERNEL_HEADERS PREPEND ${IRID_KERNEL_DIR}/)
set(IRID_KERNEL_HEADERS ${IRID_KERNEL_HEADERS} PARENT_SCOPE)

add_executable(irid_embed cl/embed_kernels.c cl/kernel_source.c base/strbuf.c
                          base/fileutil.c base/irid_error.c)
target_compile_definitions(irid_embed PRIVATE IRID_EMBED_TOOL)
target_include_directories(irid_embed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_custom_command(
  OUTPUT ${IRID_GEN}/kernels_embedded.c
  COMMAND irid_embed ${IRID_KERNEL_DIR} ${IRID_GEN}/kernels_embedded.c ${IRID_KERNEL_ENTRIES}
  DEPENDS irid_embed ${IRID_KERNEL_ENTRIES} ${IRID_KERNEL_HEADERS}
  COMMENT "Embedding OpenCL kernels"
  VERBATIM)

# --- the library, layer by layer -----------------------------------------------
set(IRID_BASE_SOURCES   base/irid_error.c base/log.c base/strbuf.c base/fileutil.c base/json.c)
set(IRID_CL_SOURCES     cl/cl_runtime.c cl/cl_errors.c cl/cl_launch.c cl/kernel_cache.c
                        cl/kernel_source.c cl/selftest_complex.c)
set(IRID_COLOUR_SOURCES colour/spectrum.c colour/cie_tables.c colour/sky.c)
set(IRID_IO_SOURCES     io/image_exr.c io/image_png.c io/csv.c)
set(IRID_FILM_SOURCES   film/stack.c film/materials.c film/film_device.c film/film_reference.c
                        film/film_chart.c)
set(IRID_GEOM_SOURCES   geom/patches.c geom/patches_bpt.c geom/patches_json.c
                        geom/patches_models.c geom/patch_split.c geom/patch_pieces.c geom/bvh.c geom/bezier_device.c
                        geom/bezier_ref.c)
set(IRID_SCENE_SOURCES  scene/scene.c scene/modulation.c scene/env_map.c)
set(IRID_RENDER_SOURCES render/render.c render/render_scene.c render/specialize.c render/film_slices.c
                        render/merge.c render/render_sky.c)

add_library(irid STATIC
  ${IRID_BASE_SOURCES} ${IRID_CL_SOURCES} ${IRID_COLOUR_SOURCES} ${IRID_IO_SOURCES}
  ${IRID_FILM_SOURCES} ${IRID_GEOM_SOURCES} ${IRID_SCENE_SOURCES} ${IRID_RENDER_SOURCES}
  ${IRID_GEN}/kernels_embedded.c)
add_library(irid::irid ALIAS irid)
# Headers are included by layer ("geom/patches.h") and kernel headers as
# "kernels/film.h"; installed, both lie under include/irid.
target_include_directories(irid PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/irid>)
target_link_libraries(irid PUBLIC OpenCL::OpenCL OpenEXR::OpenEXRCore PNG::PNG
                                  PkgConfig::JANSSON Threads::Threads m)
set_target_properties(irid PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- the CLI: main.c and one file per subcommand --------------------------------
add_executable(irid_cli
  cli/main.c cli/cli_output.c cli/cmd_devices.c cli/cmd_selftest.c cli/cmd_film.c
  cli/cmd_distance.c cli/cmd_intersect.c cli/cmd_render.c cli/render_options.c cli/cmd_merge.c)
set_target_properties(irid_cli PROPERTIES OUTPUT_NAME irid RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(irid_cli PRIVATE irid::irid)

# --- install: the CLI, the library and its headers ------------------------------
install(TARGETS irid_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS irid EXPORT irid-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(layer base cl colour io film geom scene render)
  install(DIRECTORY ${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/irid/${layer}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${IRID_KERNEL_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/irid/kernels)
install(EXPORT irid-targets NAMESPACE irid:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/irid)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/irid-config.cmake.in
  ${CMAKE_BINARY_DIR}/irid-config.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/irid)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/irid-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/irid-config.cmake ${CMAKE_BINARY_DIR}/irid-config-version.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/irid)

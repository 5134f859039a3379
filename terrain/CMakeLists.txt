roverhm_layer(roverhm_terrain terrain)
# The GDAL half of the DTM loader is a module loaded on first use (terrain/dtm_gdal_module.h):
# not a source of the layer, which links no GDAL.
get_target_property(_terrain_srcs roverhm_terrain SOURCES)
list(FILTER _terrain_srcs EXCLUDE REGEX "/terrain/dtm_gdal_module\\.cc$")
set_target_properties(roverhm_terrain PROPERTIES SOURCES "${_terrain_srcs}")
target_link_libraries(roverhm_terrain PUBLIC Eigen3::Eigen PRIVATE ${CMAKE_DL_LIBS})

add_library(roverhm_gdal MODULE dtm_gdal_module.cc)
target_compile_options(roverhm_gdal PRIVATE ${ROVERHM_WARNINGS})
target_link_libraries(roverhm_gdal PRIVATE roverhm_terrain GDAL::GDAL)
set_target_properties(roverhm_gdal PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
set(ROVERHM_GDAL_MODULE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/roverhm PARENT_SCOPE)
target_compile_definitions(roverhm_terrain PRIVATE
  ROVERHM_GDAL_MODULE_NAME="$<TARGET_FILE_NAME:roverhm_gdal>"
  ROVERHM_GDAL_MODULE_BUILD_PATH="$<TARGET_FILE:roverhm_gdal>"
  ROVERHM_GDAL_MODULE_INSTALL_RELATIVE_PATH="${CMAKE_INSTALL_LIBDIR}/roverhm/$<TARGET_FILE_NAME:roverhm_gdal>"
  ROVERHM_GDAL_MODULE_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/roverhm/$<TARGET_FILE_NAME:roverhm_gdal>")

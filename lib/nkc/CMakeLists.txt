# The compiler: catalogs and recipes, resampling and the colour integral (lut), validation against R(0),
# cheap-model fits, the rough and film tables, and the writers (headers, CSV, JSON manifest, EXR atlas).
add_library(nkcore STATIC
  lut.cpp r0_validation.cpp recipe.cpp catalog.cpp compile_catalog.cpp lut_writers.cpp exr_atlas.cpp
  cheap_models.cpp spectral_fresnel.cpp rough_tables.cpp ${PROJECT_SOURCE_DIR}/lib/film/film_lut.cpp
  ${PROJECT_BINARY_DIR}/lookup_header_text.cpp)
target_include_directories(nkcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib/templates)
target_link_libraries(nkcore PUBLIC nk_util nk_datasets nk_color nk_optics nk_tool_support nk_microfacet nk_film nk_gpu OpenEXR::OpenEXR)

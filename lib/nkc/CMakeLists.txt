# The compiler: catalogs and recipes, resampling and the colour integral (lut), validation against R(0),
# cheap-model fits, the rough and film tables, and the recipe as attributes and metadata. What it writes,
# and how, is the emit stage's (lib/outputs), which links this library; this one links nothing above it.
add_library(nkcore STATIC
  lut.cpp r0_validation.cpp recipe.cpp recipe_attributes.cpp catalog.cpp compile_catalog.cpp cheap_models.cpp
  spectral_fresnel.cpp rough_tables.cpp film_tables.cpp ${PROJECT_SOURCE_DIR}/lib/film/film_lut.cpp)
target_include_directories(nkcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib/templates)
target_link_libraries(nkcore PUBLIC nk_util nk_datasets nk_color nk_optics nk_microfacet nk_film OpenEXR::OpenEXR)
# No errno from the math functions (std::sqrt is then one instruction) and no trapping floating point (the
# selects of FresnelMedium::reflectance may then be if-converted): the Fresnel loops over angles and wavelengths
# (lut.cpp, rough_tables.cpp) vectorise. Neither option changes a value (IEEE sqrt is exact; -fopt-info-vec).
target_compile_options(nkcore PRIVATE -fno-math-errno -fno-trapping-math)

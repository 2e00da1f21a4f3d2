# The compiler: catalogs and recipes, resampling and the colour integral (lut), validation against R(0),
# cheap-model fits, the rough and film tables, and the recipe as attributes and metadata. What it writes,
# and how, is the emit stage's (lib/outputs), which links this library; this one links nothing above it.
add_library(nkcore STATIC
  lut.cpp r0_validation.cpp recipe.cpp recipe_attributes.cpp catalog.cpp compile_catalog.cpp cheap_models.cpp
  spectral_fresnel.cpp rough_tables.cpp film_tables.cpp material_cache.cpp ${PROJECT_SOURCE_DIR}/lib/film/film_lut.cpp)
target_include_directories(nkcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib/templates)
target_link_libraries(nkcore PUBLIC nk_util nk_datasets nk_color nk_optics nk_microfacet nk_film OpenEXR::OpenEXR)
# No errno from the math functions (std::sqrt is then one instruction) and no trapping floating point (the
# selects of FresnelMedium::reflectance may then be if-converted): the Fresnel loops over angles and wavelengths
# (lut.cpp, rough_tables.cpp) vectorise. Neither option changes a value (IEEE sqrt is exact; -fopt-info-vec).
target_compile_options(nkcore PRIVATE -fno-math-errno -fno-trapping-math)
# The film kernels have AVX-512 clones, whose target implies FMA: no contraction, so every clone gives the baseline's bits.
set_source_files_properties(${PROJECT_SOURCE_DIR}/lib/film/film_lut.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The cache's tests compare every output byte for byte, so they link the emit stage above this library, and run
# nkc itself for its options.
add_executable(material_cache_tests material_cache_test.cpp)
target_include_directories(material_cache_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(material_cache_tests PRIVATE nk_outputs GTest::gtest_main)
target_compile_definitions(material_cache_tests PRIVATE NKC_EXE="$<TARGET_FILE:nkc>")
add_dependencies(material_cache_tests nkc)
gtest_discover_tests(material_cache_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(nkc_tests
  fresnel_test.cpp colorimetry_test.cpp parser_test.cpp r0_validation_test.cpp lut_test.cpp outputs_test.cpp
  ciede2000_test.cpp cheap_models_test.cpp report_test.cpp fault_test.cpp dataset_defects_test.cpp recipe_test.cpp rough_tables_test.cpp)
target_link_libraries(nkc_tests PRIVATE nkcore nk_microfacet GTest::gtest_main)
target_include_directories(nkc_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/templates)  # nk_lut.h as nkc writes it
target_compile_definitions(nkc_tests PRIVATE
  NKC_EXE="$<TARGET_FILE:nkc>" NKRENDER_EXE="$<TARGET_FILE:nkrender>" EXAMPLE_EXE="$<TARGET_FILE:example_lookup>" TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_sources(nkc_tests PRIVATE readme_test.cpp cli_options_test.cpp docs_test.cpp)
# docs_test runs every tool's --help against the option lists in docs/; cli_options_test their range checks.
target_compile_definitions(nkc_tests PRIVATE NKENV_EXE="$<TARGET_FILE:nkenv>" NKSAMPLING_EXE="$<TARGET_FILE:nksampling>")
target_link_libraries(nkc_tests PRIVATE nkrender_core)  # the report's parts: gnuplot, the crop grid
target_sources(nkc_tests PRIVATE rgb_cost_test.cpp)
target_link_libraries(nkc_tests PRIVATE nk_rgb_cost)  # nkc rgb-cost's computation
add_dependencies(nkc_tests nkc nkrender nkenv nksampling nkreport example_lookup luts)
# Every test is bounded: the slowest take a few seconds in Release, a few times that under ASan + UBSan.
gtest_discover_tests(nkc_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

add_executable(nkrender_tests render_test.cpp spectral_test.cpp sampler_test.cpp fuzz_regression_test.cpp rough_render_test.cpp film_render_test.cpp environment_test.cpp cheap_fresnel_test.cpp)
target_sources(nkrender_tests PRIVATE mesh_test.cpp hardening_test.cpp env_spectral_test.cpp)
target_link_libraries(nkrender_tests PRIVATE nkrender_lib nk_microfacet GTest::gtest_main)
target_compile_definitions(nkrender_tests PRIVATE TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_sources(nkrender_tests PRIVATE bdpt_test.cpp compare_test.cpp rings_and_coins_test.cpp interreflections_test.cpp)
target_sources(nkrender_tests PRIVATE extra_integrator_test.cpp vcm_test.cpp dispersion_test.cpp)
# nkrender fresnel-maps and transport-maps: their functions compiled in, and the command itself run end to end.
target_sources(nkrender_tests PRIVATE fresnel_maps_test.cpp transport_maps_test.cpp render_output_test.cpp)
target_link_libraries(nkrender_tests PRIVATE nkrender_tools)
target_compile_definitions(nkrender_tests PRIVATE NKRENDER_EXE="$<TARGET_FILE:nkrender>")
add_dependencies(nkrender_tests nkrender)
gtest_discover_tests(nkrender_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# The atlas must open in a standard OpenEXR tool.
find_program(EXRHEADER exrheader)
if(EXRHEADER)
  add_test(NAME exrheader_opens_atlas COMMAND ${EXRHEADER} ${PROJECT_SOURCE_DIR}/generated/metals.exr)
  set_tests_properties(exrheader_opens_atlas PROPERTIES PASS_REGULAR_EXPRESSION "nkc_materials.*gold" TIMEOUT 30)
endif()

# The one GGX (ggx.h, header-only: float for the renderer and the random walk, double for the quadrature) and
# the pre-integrated GGX albedo for rough metals (see README.md): the libraries and their tests.
add_library(nk_ggx INTERFACE)
target_include_directories(nk_ggx INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_library(nk_microfacet STATIC ggx_albedo.cpp)
target_include_directories(nk_microfacet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nk_microfacet PUBLIC nk_ggx nk_util)  # ggx.h, numbers.h
# Lets the node loops vectorise their square roots (no errno to set); values are unchanged.
target_compile_options(nk_microfacet PRIVATE -fno-math-errno -fno-trapping-math)

add_executable(microfacet_tests microfacet_test.cpp ggx_test.cpp)
target_link_libraries(microfacet_tests PRIVATE nk_microfacet nk_optics GTest::gtest_main)
gtest_discover_tests(microfacet_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# The stochastic multiple-scattering GGX conductor (Heitz, Hanika, d'Eon & Dachsbacher 2016): a random walk on
# the Smith microsurface that returns its geometry and the per-bounce Fresnel cosines. It needs only the vector
# maths of nk_util (vecmath.h, pcg.h) and lib/microfacet's header-only GGX (ggx.h), so it does not link the renderer.
add_library(nk_multiscatter STATIC random_walk.cpp)
target_include_directories(nk_multiscatter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nk_multiscatter PUBLIC nk_util nk_ggx)  # vecmath.h, pcg.h; ggx.h

add_executable(multiscatter_tests multiscatter_test.cpp)
target_link_libraries(multiscatter_tests PRIVATE nk_multiscatter GTest::gtest_main)
gtest_discover_tests(multiscatter_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

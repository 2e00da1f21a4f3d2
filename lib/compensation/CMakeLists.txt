# What each multiple-scattering shortcut for rough conductors costs in CIEDE2000, against the spectral random
# walk (compensation.h); the `nkc compensation` report built on it is tools/reports/compensation_report.h.
add_library(nk_compensation STATIC compensation.cpp)
target_include_directories(nk_compensation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nk_compensation PUBLIC nkcore nk_microfacet nk_multiscatter)

add_executable(compensation_tests compensation_test.cpp)
target_link_libraries(compensation_tests PRIVATE nk_compensation GTest::gtest_main)
gtest_discover_tests(compensation_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# Exact single-layer thin-film reflectance over a measured substrate (Airy summation), and its tests.
add_library(nk_film STATIC thin_film.cpp)
target_include_directories(nk_film PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(film_tests film_test.cpp)
target_link_libraries(film_tests PRIVATE nk_film nk_optics GTest::gtest_main)
gtest_discover_tests(film_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# The coated metal's 2D (angle x thickness) RGB LUT (film_lut.cpp) is compiler code: it is built into nkcore,
# which links nk_film, so that nk_film itself stays dependency-free.
add_executable(film_lut_tests film_lut_test.cpp)
target_include_directories(film_lut_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(film_lut_tests PRIVATE nkcore GTest::gtest_main)
gtest_discover_tests(film_lut_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# What RGB renderers use instead (three wavelengths, Belcour & Barla 2017, F82-tint), for nkc film-report:
# compiler code like film_lut.cpp (it needs the colorimetry and cheap_models), so built into nkcore too.
target_sources(nkcore PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/film_shortcuts.cpp)
add_executable(film_shortcuts_tests film_shortcuts_test.cpp)
target_include_directories(film_shortcuts_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(film_shortcuts_tests PRIVATE nkcore GTest::gtest_main)
gtest_discover_tests(film_shortcuts_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

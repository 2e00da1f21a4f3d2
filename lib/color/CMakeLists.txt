# Colorimetry: the CIE observer and illuminant tables, RGB colour spaces and chromatic adaptation, CIEDE2000,
# and the Colorimetry a LUT is integrated with (read from the CIE catalog).
add_library(nk_color STATIC cie.cpp color_space.cpp ciede2000.cpp colorimetry.cpp)
target_include_directories(nk_color PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nk_color PUBLIC nk_datasets nk_util)  # WavelengthGrid (spectral_grid.h)

# Measured n, k tables: the FreeSnell and refractiveindex.info (YAML) parsers, row-order checks, and resampling
# onto a wavelength grid.
add_library(nk_datasets STATIC freesnell.cpp refractiveindex_yaml.cpp dataset.cpp row_order.cpp spectral_grid.cpp)
target_include_directories(nk_datasets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nk_datasets PUBLIC nk_util PRIVATE yaml-cpp)

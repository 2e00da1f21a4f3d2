# What the command-line tools share and the physics does not: OpenEXR/PNG image I/O, the Image type, image
# comparison and statistics, gnuplot plots, the progress bar.
add_library(nk_tool_support STATIC image_io.cpp image_compare.cpp gnuplot.cpp progress.cpp)
target_include_directories(nk_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nk_tool_support PUBLIC nk_color nk_util OpenEXR::OpenEXR PRIVATE PNG::PNG)

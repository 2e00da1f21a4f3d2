# Exact Fresnel reflectance at a smooth interface, conductor and dielectric (header only).
add_library(nk_optics INTERFACE)
target_include_directories(nk_optics INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# Small helpers every other library may use: input errors with file:line, the data search path, atomic file
# writes, JSON files, text fields, libfmt formatting, SHA-256, linear interpolation, one parallel loop.
add_library(nk_util STATIC atomic_file.cpp data_path.cpp text_fields.cpp json_file.cpp sha256.cpp)
target_include_directories(nk_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(nk_util PUBLIC NKC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # the default data search root
target_link_libraries(nk_util PUBLIC nlohmann_json::nlohmann_json fmt::fmt Threads::Threads PRIVATE OpenSSL::Crypto)

add_executable(util_tests enum_names_test.cpp)
target_link_libraries(util_tests PRIVATE nk_util GTest::gtest_main)
gtest_discover_tests(util_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

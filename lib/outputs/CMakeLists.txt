# nkc's emit stage: write_outputs and the table of outputs (outputs.h), one file per output. Every .cpp here
# but the tests is part of it, so adding an output is its file and its line in the table (outputs.cpp).
file(GLOB NK_OUTPUT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER NK_OUTPUT_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(nk_outputs STATIC ${NK_OUTPUT_SOURCES} ${PROJECT_BINARY_DIR}/lookup_header_text.cpp)
target_include_directories(nk_outputs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nk_outputs PUBLIC nkcore nk_gpu nk_tool_support)

# The table as it stands, and an output registered by a test-only file (extra_output_test.cpp) written with
# the others.
add_executable(outputs_tests outputs_table_test.cpp extra_output_test.cpp staged_folder_test.cpp gltf_test.cpp
                            text_support_test.cpp)
target_include_directories(outputs_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(outputs_tests PRIVATE nk_outputs GTest::gtest_main)
gtest_discover_tests(outputs_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# No library depends on itself, through any chain of links (cmake --graphviz over a fresh configure).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME library_cycles COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_library_cycles.py
                                       ${CMAKE_COMMAND} ${PROJECT_SOURCE_DIR})
  set_tests_properties(library_cycles PROPERTIES TIMEOUT 180)
endif()

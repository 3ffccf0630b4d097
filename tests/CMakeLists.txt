find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB GLP_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(glparity_tests ${GLP_TEST_SOURCES})
target_link_libraries(glparity_tests PRIVATE glparity_tools GTest::gtest GTest::gtest_main)
target_compile_definitions(glparity_tests PRIVATE
  GLP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  GLP_CLI_PATH="$<TARGET_FILE:glparity>")
add_dependencies(glparity_tests glparity)
gtest_discover_tests(glparity_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

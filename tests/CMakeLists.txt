find_package(GTest REQUIRED)
file(GLOB DEFLECT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(deflect_tests ${DEFLECT_TEST_SOURCES})
# OpenImageIO directly: the tests make and inspect files with it (the shipped
# binary loads it only through the deflect_oiio module).
target_link_libraries(deflect_tests PRIVATE deflect_lib deflect_warnings deflect_fuzz_entries GTest::gtest_main
                      PkgConfig::OIIO)
# The command-line tests run the real binary against scenes in a scratch folder.
target_compile_definitions(deflect_tests PRIVATE
  DEFLECT_BINARY="$<TARGET_FILE:deflect>"
  DEFLECT_SCULPT_BINARY="$<TARGET_FILE:deflect_sculpt>"
  DEFLECT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(deflect_tests deflect deflect_sculpt)
include(GoogleTest)
gtest_discover_tests(deflect_tests DISCOVERY_TIMEOUT 60)

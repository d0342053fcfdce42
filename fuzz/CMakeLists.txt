# The entry points are plain library code, built in every configuration that
# needs them: the regression test replays kept inputs through them with any
# compiler. The libFuzzer binaries exist only in a -DDEFLECT_FUZZ=ON build.
file(GLOB DEFLECT_FUZZ_ENTRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/entries/*.cpp)
add_library(deflect_fuzz_entries STATIC ${DEFLECT_FUZZ_ENTRY_SOURCES})
target_include_directories(deflect_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(deflect_fuzz_entries PUBLIC deflect_lib PRIVATE deflect_warnings)

if(DEFLECT_FUZZ)
  set(DEFLECT_FUZZ_TARGETS scene nifti nrrd raw_volume mesh deflector_arg image)
  foreach(target IN LISTS DEFLECT_FUZZ_TARGETS)
    add_executable(fuzz_${target} fuzzer_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE DEFLECT_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE deflect_fuzz_entries deflect_warnings)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_${target} deflect_oiio)  # `image` loads it for anything but plain PNG
    set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  endforeach()
endif()

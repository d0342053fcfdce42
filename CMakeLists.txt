cmake_minimum_required(VERSION 3.20)
project(deflect VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DEFLECT_WERROR "Treat warnings in the project's own code as errors" OFF)
option(DEFLECT_BENCH "Build the benchmarks" ON)
option(DEFLECT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(DEFLECT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (fuzz/, docs/reliability.md): every file is instrumented for
# coverage and built with ASan and UBSan; the targets link libFuzzer's main.
option(DEFLECT_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(DEFLECT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DEFLECT_FUZZ needs clang (libFuzzer): configure with CXX=clang++ or use `make fuzz`")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)  # volumes: .nii.gz and gzip-encoded NRRD
find_package(OpenEXR REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
# OpenImageIO's CMake package insists on its command-line tools; pkg-config does not.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

add_library(deflect_warnings INTERFACE)
target_compile_options(deflect_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${DEFLECT_WERROR}>:-Werror>)

file(GLOB_RECURSE DEFLECT_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER DEFLECT_LIB_SOURCES EXCLUDE REGEX ".*/src/(cli|warp/oiio)/.*")
add_library(deflect_lib STATIC ${DEFLECT_LIB_SOURCES})
target_include_directories(deflect_lib PUBLIC src)
target_compile_definitions(deflect_lib PUBLIC DEFLECT_VERSION="${PROJECT_VERSION}"
                           PRIVATE DEFLECT_MODULE_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(deflect_lib PUBLIC TBB::tbb nlohmann_json::nlohmann_json fmt::fmt PNG::PNG
                      OpenEXR::OpenEXR embree assimp::assimp ZLIB::ZLIB ${CMAKE_DL_LIBS}
                      PRIVATE deflect_warnings)

# OpenImageIO (JPEG, TIFF, EXR and unusual PNG for `warp`) lives in a module
# loaded on first use: linked in, its 200-odd dependencies cost every start of
# the binary about 0.6 s of CPU. It sits next to the executable, which looks
# there first (warp/image_codec_loader.cpp); being part of this project it gets
# the same compile flags, sanitizers included.
file(GLOB DEFLECT_OIIO_SOURCES CONFIGURE_DEPENDS src/warp/oiio/*.cpp)
add_library(deflect_oiio MODULE ${DEFLECT_OIIO_SOURCES})
target_include_directories(deflect_oiio PRIVATE src)
target_link_libraries(deflect_oiio PRIVATE PkgConfig::OIIO deflect_warnings)
set_target_properties(deflect_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The command line: one file per subcommand, kept out of the library.
file(GLOB DEFLECT_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(deflect ${DEFLECT_CLI_SOURCES})
target_link_libraries(deflect PRIVATE deflect_lib deflect_warnings CLI11::CLI11)
set_target_properties(deflect PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(deflect deflect_oiio)

# A program that uses the library as a user would (docs/library.md); a test
# runs it, so the example keeps building and keeps telling the truth.
add_executable(deflect_sculpt examples/library/sculpt.cpp)
target_link_libraries(deflect_sculpt PRIVATE deflect_lib deflect_warnings)
set_target_properties(deflect_sculpt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples/library)

include(CTest)
if(BUILD_TESTING OR DEFLECT_FUZZ)
  add_subdirectory(fuzz)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(DEFLECT_BENCH)
  add_subdirectory(bench)
endif()

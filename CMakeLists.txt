cmake_minimum_required(VERSION 3.25)
project(tessera VERSION 0.1.0 LANGUAGES CXX)

option(TESSERA_TESTS "Build the GoogleTest suites" ON)
option(TESSERA_BENCH "Build the Google Benchmark programs" ON)
option(TESSERA_PEERS "Build the peer benchmarks (meshoptimizer, tinyobjloader, ...)" OFF)
option(TESSERA_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
option(TESSERA_WERROR "Treat warnings as errors" OFF)
option(TESSERA_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Portable -O2 (DESIGN.md "Speed"); wide SIMD comes from runtime dispatch, never -march=native.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")

find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(hwy REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)

# Options every Tessera target compiles with. -ffp-contract=off keeps float results identical
# across compilers and SIMD targets (DESIGN.md "Notes on the chosen libraries").
add_library(tessera_options INTERFACE)
target_compile_options(tessera_options INTERFACE -Wall -Wextra -Wpedantic -ffp-contract=off
                       $<$<BOOL:${TESSERA_WERROR}>:-Werror>)
if(TESSERA_TESTS)
  # Internal invariants are checked in tests even in Release builds (DESIGN.md "Errors").
  target_compile_definitions(tessera_options INTERFACE TESSERA_ENABLE_ASSERTS=1)
endif()
if(TESSERA_SANITIZE)
  target_compile_options(tessera_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(tessera_options INTERFACE -fsanitize=address,undefined)
endif()

if(TESSERA_FUZZ)
  # Coverage instrumentation for the library too, so libFuzzer sees inside the parsers.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# tessera_module(NAME DEPS <modules> LIBS <external>) — one library per module, sources globbed
# from src/tessera/NAME (and its sub-folders). A module links only the modules DESIGN.md allows
# above it, which keeps the include graph a DAG.
function(tessera_module name)
  cmake_parse_arguments(M "" "" "DEPS;LIBS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/tessera/${name}/*.cpp)
  set(deps)
  foreach(d ${M_DEPS})
    list(APPEND deps tessera_${d})
  endforeach()
  if(srcs)
    add_library(tessera_${name} STATIC ${srcs})
    target_include_directories(tessera_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(tessera_${name} PUBLIC ${deps} ${M_LIBS} PRIVATE tessera_options)
  else()  # a module with headers only (or none yet)
    add_library(tessera_${name} INTERFACE)
    target_include_directories(tessera_${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(tessera_${name} INTERFACE ${deps} ${M_LIBS})
  endif()
  add_library(tessera::${name} ALIAS tessera_${name})
endfunction()

tessera_module(core LIBS TBB::tbb fmt::fmt ${STB_LIBRARY})
target_include_directories(tessera_core PRIVATE ${STB_INCLUDE_DIR})
tessera_module(geometry DEPS core)
tessera_module(mesh DEPS core geometry)
target_link_libraries(tessera_mesh PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF
                      nlohmann_json::nlohmann_json)
target_include_directories(tessera_mesh PRIVATE ${STB_INCLUDE_DIR})
tessera_module(scene DEPS core geometry mesh)
target_link_libraries(tessera_scene PRIVATE nlohmann_json::nlohmann_json)
tessera_module(visibility DEPS core geometry mesh scene)
tessera_module(raster DEPS core geometry mesh scene LIBS hwy::hwy)
target_link_libraries(tessera_raster PRIVATE nlohmann_json::nlohmann_json)
tessera_module(render DEPS core geometry mesh scene visibility raster)

# Every module, for the programs at the top (the CLI, benchmarks, fuzzers).
set(TESSERA_MODULES core geometry mesh scene visibility raster render)

# Mesa's software OpenGL (OSMesa, libosmesa6-dev): the independent reference of the raster
# tests (tests/peers) and the llvmpipe peer benchmark; never linked into the library.
find_package(PkgConfig)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
if(OSMESA_FOUND AND (TESSERA_TESTS OR TESSERA_PEERS))
  file(GLOB osmesa_ref_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/peers/osmesa/*.cpp)
endif()
if(osmesa_ref_srcs)
  add_library(tessera_osmesa_ref STATIC ${osmesa_ref_srcs})
  target_include_directories(tessera_osmesa_ref PUBLIC ${PROJECT_SOURCE_DIR}/bench/peers)
  target_link_libraries(tessera_osmesa_ref PUBLIC tessera::all PkgConfig::OSMESA
                        PRIVATE tessera_options)
  target_compile_definitions(tessera_osmesa_ref PUBLIC TESSERA_HAVE_OSMESA=1)
endif()
add_library(tessera_all INTERFACE)
foreach(m ${TESSERA_MODULES})
  target_link_libraries(tessera_all INTERFACE tessera_${m})
endforeach()
add_library(tessera::all ALIAS tessera_all)

# The command line: one file per subcommand.
file(GLOB app_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/tessera/*.cpp)
add_executable(tessera ${app_srcs})
target_link_libraries(tessera PRIVATE tessera::all CLI11::CLI11 nlohmann_json::nlohmann_json
                      tessera_options)

if(TESSERA_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One test program per module: tests/<module>/*.cpp.
  foreach(m ${TESSERA_MODULES})
    file(GLOB_RECURSE test_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${m}/*.cpp)
    if(test_srcs)
      add_executable(test_${m} ${test_srcs})
      target_link_libraries(test_${m} PRIVATE tessera::${m} GTest::gtest GTest::gtest_main
                            tessera_options)
      target_compile_definitions(test_${m} PRIVATE
                                 TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      gtest_discover_tests(test_${m} DISCOVERY_TIMEOUT 60)
    endif()
  endforeach()
  # Tests against peer libraries (tests/peers): skipped with a message where a peer is missing.
  file(GLOB peer_test_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/peers/*.cpp)
  if(peer_test_srcs)
    add_executable(test_peers ${peer_test_srcs})
    target_link_libraries(test_peers PRIVATE tessera::all GTest::gtest GTest::gtest_main
                          tessera_options)
    if(TARGET tessera_osmesa_ref)
      target_link_libraries(test_peers PRIVATE tessera_osmesa_ref)
    endif()
    target_compile_definitions(test_peers PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(test_peers DISCOVERY_TIMEOUT 60)
  endif()
  add_test(NAME cli COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/run.sh $<TARGET_FILE:tessera>)
endif()

if(TESSERA_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  foreach(src ${bench_srcs})
    get_filename_component(n ${src} NAME_WE)
    add_executable(${n} ${src})
    target_link_libraries(${n} PRIVATE tessera::all benchmark::benchmark tessera_options)
  endforeach()
endif()

if(TESSERA_PEERS)
  find_package(meshoptimizer REQUIRED)
  find_package(benchmark REQUIRED)
  # OpenSceneGraph 3.6 (libopenscenegraph-dev) for the scene-graph peer benchmark.
  find_package(OpenSceneGraph 3.6 COMPONENTS osg osgUtil)
  file(GLOB peer_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/peers/*.cpp)
  foreach(src ${peer_srcs})
    get_filename_component(n ${src} NAME_WE)
    add_executable(peer_${n} ${src})
    target_link_libraries(peer_${n} PRIVATE tessera::all benchmark::benchmark
                          meshoptimizer::meshoptimizer tinyobjloader::tinyobjloader tessera_options)
    if(TARGET tessera_osmesa_ref)
      target_link_libraries(peer_${n} PRIVATE tessera_osmesa_ref)
    endif()
    if(OPENSCENEGRAPH_FOUND)
      target_include_directories(peer_${n} PRIVATE ${OPENSCENEGRAPH_INCLUDE_DIRS})
      target_link_libraries(peer_${n} PRIVATE ${OPENSCENEGRAPH_LIBRARIES})
      target_compile_definitions(peer_${n} PRIVATE TESSERA_HAVE_OSG=1)
    endif()
  endforeach()
endif()

if(TESSERA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TESSERA_FUZZ needs clang (CXX=clang++)")
  endif()
  file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/*.cpp)
  foreach(src ${fuzz_srcs})
    get_filename_component(n ${src} NAME_WE)
    add_executable(${n} ${src})
    target_compile_options(${n} PRIVATE -fsanitize=fuzzer)
    target_link_options(${n} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${n} PRIVATE tessera::all tessera_options)
  endforeach()
endif()

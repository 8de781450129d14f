cmake_minimum_required(VERSION 3.18)
project(rangebrep VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Position-independent code everywhere: the Python module (python/) links
# the stage libraries into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(RANGEBREP_BUILD_TESTS "Build the gtest suite" ON)
option(RANGEBREP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# STEP output (src/step) when OpenCASCADE is installed; OFF builds without.
option(RANGEBREP_WITH_STEP "Write STEP through OpenCASCADE if it is found" ON)
# make test-sanitize: everything built with AddressSanitizer and
# UndefinedBehaviorSanitizer; the first report ends the program. Both
# sanitized builds leave out UBSan's dynamic-type check (vptr): CGAL's
# Arrangement_2 iterators and Lazy numbers downcast list sentinels and
# bases to types they are not (in CGAL's headers, reported on every
# arrangement), which would hide everything else.
option(RANGEBREP_SANITIZE "Build with ASan and UBSan" OFF)
# make fuzz: libFuzzer targets (fuzz/), clang only; everything else built
# for them with ASan, UBSan and the fuzzer's coverage.
option(RANGEBREP_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(RANGEBREP_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize=vptr -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RANGEBREP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr
                      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# libpng and libtiff directly, not OpenCV's imgcodecs: that pulls in some 130
# shared libraries (DICOM, HEIF, ...) whose loading and initialisers took
# 0.1 s of every run of the command line, more than a reconstruction.
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
find_package(CGAL 5.5 REQUIRED)
# CGAL single-threaded, in every translation unit alike (one definition of
# its templates): its lazy exact numbers then skip std::call_once, whose
# first call for each number is a futex system call in glibc, a third of
# the exact stage's time on ABW images. The exact stage's entry points hold
# one lock instead (src/geom), so they may still be called from threads.
add_compile_definitions(CGAL_HAS_NO_THREADS)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# batch -j: images reconstructed in parallel (src/batch).
find_package(TBB REQUIRED)

add_subdirectory(src)
if(RANGEBREP_FUZZ)
  add_subdirectory(fuzz)
endif()

if(RANGEBREP_BUILD_TESTS)
  enable_testing()
endif()
# Not under the sanitizers: an instrumented module cannot load into an
# uninstrumented interpreter.
option(RANGEBREP_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(RANGEBREP_BUILD_PYTHON AND NOT RANGEBREP_SANITIZE AND NOT RANGEBREP_FUZZ)
  add_subdirectory(python)
endif()
if(RANGEBREP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(RANGEBREP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

# Every tests/*_test.cc is one gtest program; its tests are registered with
# CTest one by one. RANGEBREP_SHARED_DIR points at ../shared, which tests
# that use it check for and skip themselves without.
include(GoogleTest)
# OpenCV writes the TIFF and reads the colour PNG fixtures of the io tests:
# an encoder and decoder independent of ours.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
file(GLOB RANGEBREP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${RANGEBREP_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  # <stage>_..._test.cc links only rangebrep_<stage> (and what it needs), so
  # a stage's tests build without the others; other tests link everything.
  string(REGEX MATCH "^[a-z]+" stage ${name})
  if(TARGET rangebrep_${stage} AND NOT stage STREQUAL "cli")
    set(lib rangebrep_${stage})
  else()
    set(lib rangebrep)
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest_main
    nlohmann_json::nlohmann_json)
  if(name STREQUAL "io_grey_image_test" OR name STREQUAL "io_depth_input_test")
    target_link_libraries(${name} PRIVATE ${OpenCV_LIBS} TIFF::TIFF)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    RANGEBREP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RANGEBREP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    RANGEBREP_CLI="$<TARGET_FILE:rangebrep_cli>")
  if(name MATCHES "^exact_")
    # Exact expectations are GMP rationals (tests/exact_fixture.h).
    target_link_libraries(${name} PRIVATE gmpxx gmp)
  endif()
  if(name STREQUAL "fuzz_regression_test")
    # The fuzz targets themselves, run over the saved inputs.
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_targets.cc)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
  endif()
  if(name STREQUAL "package_test")
    # Installs this build and builds tests/package/ against it; a sanitized
    # build's libraries need the same flags in the outside project.
    if(RANGEBREP_SANITIZE)
      set(consumer_flags "-fsanitize=address,undefined")
    else()
      set(consumer_flags "")
    endif()
    target_compile_definitions(${name} PRIVATE
      RANGEBREP_BINARY_DIR="${PROJECT_BINARY_DIR}"
      RANGEBREP_CMAKE_COMMAND="${CMAKE_COMMAND}"
      RANGEBREP_CONSUMER_FLAGS="${consumer_flags}")
  endif()
  if(name MATCHES "^cli_")
    add_dependencies(${name} rangebrep_cli rangebrep_man)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    DISCOVERY_TIMEOUT 60)
endforeach()

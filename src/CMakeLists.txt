# One static library per pipeline stage (rangebrep_<stage>), each linking the
# stages it reads from, and `rangebrep`, the whole library. CGAL is linked only
# into the stages whose .cc files include it (see DESIGN.md).
include(GNUInstallDirs)

function(rangebrep_stage name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(rangebrep_${name} STATIC ${ARG_SOURCES})
  target_include_directories(rangebrep_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(rangebrep_${name} PUBLIC Eigen3::Eigen ${ARG_DEPENDS}
    PRIVATE ${ARG_PRIVATE_DEPENDS})
  target_compile_options(rangebrep_${name} PRIVATE -Wall -Wextra)
  set_property(GLOBAL APPEND PROPERTY RANGEBREP_STAGES rangebrep_${name})
endfunction()

add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(synth)
add_subdirectory(eval)
add_subdirectory(noise)
add_subdirectory(edges)
add_subdirectory(segment)
add_subdirectory(lines)
add_subdirectory(geom)
add_subdirectory(brep)
add_subdirectory(pipeline)
add_subdirectory(step)
add_subdirectory(batch)
add_subdirectory(solid)
add_subdirectory(sweep)

add_library(rangebrep INTERFACE)
get_property(stages GLOBAL PROPERTY RANGEBREP_STAGES)
target_link_libraries(rangebrep INTERFACE ${stages})

add_executable(rangebrep_cli)
add_subdirectory(cli)
set_target_properties(rangebrep_cli PROPERTIES
  OUTPUT_NAME rangebrep
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(rangebrep_cli PRIVATE rangebrep CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(rangebrep_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(rangebrep_cli PRIVATE -Wall -Wextra)
target_compile_definitions(rangebrep_cli PRIVATE
  RANGEBREP_VERSION="${PROJECT_VERSION}")
# rangebrep.1, the man page, from the command line's own --help.
set(RANGEBREP_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
  "The Python the module is built for and the man page made with")
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/rangebrep.1
  COMMAND ${RANGEBREP_PYTHON_EXECUTABLE}
    ${PROJECT_SOURCE_DIR}/scripts/make-man.py $<TARGET_FILE:rangebrep_cli>
    ${PROJECT_BINARY_DIR}/rangebrep.1
  DEPENDS rangebrep_cli ${PROJECT_SOURCE_DIR}/scripts/make-man.py
  COMMENT "Writing the man page rangebrep.1")
add_custom_target(rangebrep_man ALL DEPENDS ${PROJECT_BINARY_DIR}/rangebrep.1)
install(FILES ${PROJECT_BINARY_DIR}/rangebrep.1
  DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
# The command line allocates with jemalloc on transparent huge pages where
# it can (src/cli/main.cc: three times faster on 27-megapixel images). Not
# under the sanitizers, which bring their own allocator.
find_library(RANGEBREP_JEMALLOC_LIBRARY jemalloc)
if(RANGEBREP_JEMALLOC_LIBRARY AND NOT RANGEBREP_SANITIZE AND NOT RANGEBREP_FUZZ)
  target_link_libraries(rangebrep_cli PRIVATE ${RANGEBREP_JEMALLOC_LIBRARY})
  target_compile_definitions(rangebrep_cli PRIVATE RANGEBREP_JEMALLOC)
else()
  message(STATUS "rangebrep: the command line uses the C library's malloc")
endif()

# cmake --install: the headers, the static libraries, the command line and
# a CMake package, so that find_package(rangebrep) gives rangebrep::rangebrep
# (tests/package_test.cc builds a project against it).
include(CMakePackageConfigHelpers)
install(TARGETS rangebrep ${stages} EXPORT rangebrepTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS rangebrep_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/rangebrep
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(RANGEBREP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rangebrep)
install(EXPORT rangebrepTargets NAMESPACE rangebrep::
  DESTINATION ${RANGEBREP_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rangebrepConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rangebrepConfig.cmake
  INSTALL_DESTINATION ${RANGEBREP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rangebrepConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rangebrepConfig.cmake
  ${PROJECT_BINARY_DIR}/rangebrepConfigVersion.cmake
  DESTINATION ${RANGEBREP_CMAKE_DIR})

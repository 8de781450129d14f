# Every benchmarks/*_benchmark.cc is one Google Benchmark program.
file(GLOB RANGEBREP_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(source ${RANGEBREP_BENCHMARK_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE rangebrep benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE RANGEBREP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The sweep reports (issue 20): a plain program, not a Google Benchmark.
add_executable(sweep_report sweep_report.cc)
target_link_libraries(sweep_report PRIVATE rangebrep)

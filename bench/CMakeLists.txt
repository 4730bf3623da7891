find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(bench_sources)
  add_executable(lvstab_bench ${bench_sources})
  target_link_libraries(lvstab_bench PRIVATE lvstab::model lvstab::pogo lvstab::fit lvstab::uncertainty
                                             benchmark::benchmark_main lvstab_warnings)
  target_compile_definitions(lvstab_bench PRIVATE LVSTAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 LVSTAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(TARGET lvstab)
    add_dependencies(lvstab_bench lvstab)  # whole-process benchmarks run build/lvstab
  endif()
  set_target_properties(lvstab_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# Every bench/bench_*.cpp is one Google Benchmark program (build/bench/bench_*).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
list(FILTER BENCH_SOURCES EXCLUDE REGEX "bench_fixes\\.cpp$")  # built by liggghts_fixes/
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE cfd benchmark::benchmark benchmark::benchmark_main)
endforeach()

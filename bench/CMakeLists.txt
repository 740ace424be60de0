# Every bench/bench_*.cpp is one Google Benchmark program (build/bench/bench_*).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
list(FILTER BENCH_SOURCES EXCLUDE REGEX "bench_fixes\\.cpp$")  # below: it runs LIGGGHTS
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE cfd benchmark::benchmark benchmark::benchmark_main)
endforeach()

# The scheme map (accuracy, stability and cost of every gas scheme; a plain program, not a
# Google Benchmark): it shares its runs with tests/cfd/test_stability_limits.cpp.
add_executable(scheme_map ${CMAKE_CURRENT_SOURCE_DIR}/scheme_map.cpp)
target_include_directories(scheme_map PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(scheme_map PRIVATE cfd)

# LIGGGHTS with and without the gas fixes, paired in one process (its own main(): build/bench_fixes).
add_executable(bench_fixes ${CMAKE_CURRENT_SOURCE_DIR}/bench_fixes.cpp)
target_link_libraries(bench_fixes PRIVATE cfddem_liggghts_fixes benchmark::benchmark)
set_target_properties(bench_fixes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

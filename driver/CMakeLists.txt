add_executable(cfddem main.cpp run.cpp run_settings.cpp summary.cpp)
target_link_libraries(cfddem PRIVATE cfd coupling)
set_target_properties(cfddem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

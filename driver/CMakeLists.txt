# The code's version for summary.json and --version, taken at every build (not only at configure).
set(CODE_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/driver/code_version.hpp)
add_custom_target(cfddem_code_version
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                          -DOUTPUT=${CODE_VERSION_HEADER} -P ${CMAKE_CURRENT_SOURCE_DIR}/code_version.cmake
                  BYPRODUCTS ${CODE_VERSION_HEADER})

add_executable(cfddem main.cpp run.cpp run_settings.cpp summary.cpp)
add_dependencies(cfddem cfddem_code_version)
target_include_directories(cfddem PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(cfddem PRIVATE cfd coupling)
set_target_properties(cfddem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# liggghts_fixes/: LIGGGHTS fix styles for gas–parcel exchange, registered into Debian's packaged
# LIGGGHTS 3.8.0 at start-up (see register_fixes.cpp). Knows only gas_field.h, never cfd/.

get_filename_component(CFDDEM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

# The correlations run per parcel and DEM step across translation units: let the compiler inline
# them into the fixes where it can (link-time optimisation, if the toolchain supports it).
include(CheckIPOSupported)
check_ipo_supported(RESULT CFDDEM_FIXES_IPO OUTPUT CFDDEM_FIXES_IPO_MESSAGE LANGUAGES CXX)

# Correlations and the prescribed gas field: plain C++, unit-tested without LIGGGHTS.
add_library(cfddem_gas_models STATIC
  models/drag_models.cpp
  models/heat_models.cpp
  models/tabulated_models.cpp
  models/prescribed_gas_field.cpp)
target_include_directories(cfddem_gas_models PUBLIC ${CFDDEM_ROOT})
target_compile_features(cfddem_gas_models PUBLIC cxx_std_17)

# LIGGGHTS headers are not warning-clean: SYSTEM. LAMMPS_SMALLBIG matches the Debian build
# (register_fixes.cpp static_asserts the integer sizes; tests/fixes checks them at run time).
add_library(liggghts_headers INTERFACE)
target_include_directories(liggghts_headers SYSTEM INTERFACE ${LIGGGHTS_INCLUDE_DIR})
target_compile_definitions(liggghts_headers INTERFACE LAMMPS_SMALLBIG)
target_link_libraries(liggghts_headers INTERFACE ${LIGGGHTS_LIBRARY} MPI::MPI_CXX)

add_library(cfddem_liggghts_fixes STATIC
  fix_args.cpp
  fix_gas_field.cpp
  fix_gas_field_prescribed.cpp
  fix_gas_exchange.cpp
  fix_gas_drag.cpp
  fix_gas_pressure_gradient.cpp
  fix_gas_heat_gunn.cpp
  register_fixes.cpp)
target_link_libraries(cfddem_liggghts_fixes PUBLIC cfddem_gas_models liggghts_headers)
set_target_properties(cfddem_liggghts_fixes PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CFDDEM_FIXES_IPO)
  set_target_properties(cfddem_gas_models cfddem_liggghts_fixes PROPERTIES
                        INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
endif()

# The lmp-like executable users run plain LIGGGHTS scripts with.
add_executable(liggghts_cfddem liggghts_cfddem_main.cpp)
target_link_libraries(liggghts_cfddem PRIVATE cfddem_liggghts_fixes)
set_target_properties(liggghts_cfddem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

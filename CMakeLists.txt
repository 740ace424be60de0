cmake_minimum_required(VERSION 3.18)
project(cfddem LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# The code is built where it runs (setup.sh, CI), so tune for this CPU unless told otherwise.
option(CFDDEM_NATIVE "Optimise for the building machine's CPU (-march=native)" ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(CFDDEM_NATIVE)
  string(APPEND CMAKE_CXX_FLAGS_RELEASE " -march=native")
endif()
# `omp simd` loops (no OpenMP run time) and a sqrt without errno side effects, so that the face
# loops vectorise (docs/fluxes.md). The code never reads errno.
add_compile_options(-fopenmp-simd -fno-math-errno)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# Sanitizers for all our targets, e.g. -DCFDDEM_SANITIZE=address,undefined (empty: none). Build
# and test with ASAN_OPTIONS=detect_leaks=0:suppressions=<source>/tests/support/asan_liggghts.supp
# (test discovery runs the tests, and OpenMPI's leaks from MPI_Init/MPI_Finalize would fail it).
set(CFDDEM_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for all targets (empty: none)")
if(CFDDEM_SANITIZE)
  add_compile_options(-fsanitize=${CFDDEM_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CFDDEM_SANITIZE})
endif()

# ---- dependencies: Debian packages only (scripts/setup.sh installs them) -------------------------
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

find_path(HDF5_PARALLEL_INCLUDE_DIR hdf5.h PATHS /usr/include/hdf5/openmpi NO_DEFAULT_PATH REQUIRED)
find_library(HDF5_PARALLEL_LIBRARY hdf5_openmpi REQUIRED)
find_path(LIGGGHTS_INCLUDE_DIR lammps.h PATHS /usr/include/liggghts NO_DEFAULT_PATH REQUIRED)
find_library(LIGGGHTS_LIBRARY liggghts REQUIRED)

enable_testing()

# ---- cfd/: the gas solver library (knows nothing of LIGGGHTS) ---------------------------------
file(GLOB CFD_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cfd/*.cpp ${CMAKE_SOURCE_DIR}/cfd/*/*.cpp)
add_library(cfd STATIC ${CFD_SOURCES})
target_include_directories(cfd PUBLIC ${CMAKE_SOURCE_DIR} ${HDF5_PARALLEL_INCLUDE_DIR})
target_link_libraries(cfd PUBLIC MPI::MPI_CXX tomlplusplus::tomlplusplus ${HDF5_PARALLEL_LIBRARY})

# ---- liggghts_fixes/: LIGGGHTS fix styles (know only the gas-field interface) -----------------
add_subdirectory(liggghts_fixes)

# ---- coupling/ and the driver -----------------------------------------------------------------
add_subdirectory(coupling)
add_subdirectory(driver)

# ---- tests and benchmarks ---------------------------------------------------------------------
add_subdirectory(tests)
add_subdirectory(bench)

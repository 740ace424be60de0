include(GoogleTest)

# main() of the C++ test executables: GoogleTest inside MPI.
add_library(mpi_test_main STATIC support/mpi_test_main.cpp)
target_link_libraries(mpi_test_main PUBLIC MPI::MPI_CXX GTest::gtest)

# Every tests/cfd/test_*.cpp is one GoogleTest executable linked against the gas library.
file(GLOB CFD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cfd/test_*.cpp)
foreach(src ${CFD_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE cfd mpi_test_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cfd)
endforeach()

# The cfd tests written for any number of ranks (they reduce over the slabs with MPI) also run
# whole on 2 ranks, one ctest each (ctest -L cfd_2ranks). test_stability_limits refuses more
# than one rank; the unit tests of fluxes, models and reconstruction use no solver.
foreach(name test_solver_conservation test_solver_nozzle test_solver_rest_state test_solver_riemann
             test_solver_shock_reflection test_solver_smooth test_solver_sources
             test_solver_boundaries test_solver_budgets test_output)
  add_test(NAME cfd.${name}.2ranks
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --allow-run-as-root
                   --oversubscribe $<TARGET_FILE:${name}>)
  set_tests_properties(cfd.${name}.2ranks PROPERTIES LABELS cfd_2ranks PROCESSORS 2 TIMEOUT 300)
endforeach()

add_subdirectory(fixes)
add_subdirectory(driver)
add_subdirectory(coupling)

# Python tools of the validation scene (Debian's python3 with numpy, matplotlib, h5py).
add_test(NAME scripts.make_curtain COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_make_curtain.py)
add_test(NAME scripts.plot_shock_curtain COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_plot_shock_curtain.py)
add_test(NAME scripts.model_sensitivity COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_model_sensitivity.py)
add_test(NAME scripts.plot_gas_run COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_plot_gas_run.py)
# The folder layout is the architecture: no #include crosses it the wrong way.
# docs/tutorial.md: its commands run as written and its quoted figures are the runs'.
add_test(NAME scripts.tutorial COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_tutorial.py
                                       ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(scripts.tutorial PROPERTIES TIMEOUT 300)
add_test(NAME scripts.layering COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/check_layering.py ${LIGGGHTS_INCLUDE_DIR})

# The reduced shock / particle-curtain scene and the physics it must show (a few seconds), and
# what each of in.curtain's physics switches changes (fourteen runs of it, about 35 s).
add_test(NAME validation.reduced_shock_curtain
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_reduced_scene.py ${CMAKE_BINARY_DIR})
add_test(NAME validation.physics_switches
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_physics_switches.py ${CMAKE_BINARY_DIR})

# Coupling tests: stencil/deposition unit tests (1 and 2 ranks) and coupled cfddem runs checked
# by check_coupled_runs.py.
add_executable(test_stencil_deposition test_stencil_deposition.cpp)
target_link_libraries(test_stencil_deposition PRIVATE coupling mpi_test_main)
add_test(NAME coupling.stencil_deposition.1rank COMMAND test_stencil_deposition)
add_test(NAME coupling.stencil_deposition.2ranks
         COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:test_stencil_deposition>)
foreach(check drag_momentum_exact momentum_exact_across_periodic_sides
              pressure_gradient_momentum_exact
              pressure_gradient_momentum_central pressure_gradient_deposited drag_momentum_with_alpha heat_exact energy_total static_bed
              dilute_cloud_ode ranks_dilute ranks_uneven_slabs ranks_colliding
              ranks_pressure_gradient_forms ranks_volume_fraction_without_feedback bad_inputs
              drag_unstable output_interval_below_dem_step sample_on_update
              substeps_within_cfl)
  add_test(NAME coupling.${check}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_coupled_runs.py ${CMAKE_BINARY_DIR} ${check})
endforeach()

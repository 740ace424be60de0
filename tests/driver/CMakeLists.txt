# Tests that run the cfddem executable:
# identical outputs on 1, 2 and 3 MPI ranks, the table of bad inputs (exit 1), and a run that goes
# unphysical (exit 3), and the times of the outputs of a gas-only run. See docs/verification.md.
# The system interpreter (DESIGN.md sec. 2), not whatever python3 comes first on PATH.
find_program(VERIFICATION_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(VERIFICATION_CASES ${CMAKE_SOURCE_DIR}/cases/verification)
set(DRIVER_TEST_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR})
set(DRIVER_TEST_WORK ${CMAKE_CURRENT_BINARY_DIR})
# Byte-identical outputs across rank counts are guaranteed only without FMA contraction.
set(RANKS_COMPARISON "")
if(CMAKE_CXX_FLAGS MATCHES "-ffp-contract=off")
  set(RANKS_COMPARISON --bitwise)
endif()

add_test(NAME driver_ranks_identical_shock_over_porous_box
         COMMAND ${VERIFICATION_PYTHON} ${DRIVER_TEST_SCRIPTS}/compare_ranks.py
                 --cfddem $<TARGET_FILE:cfddem> --mpiexec ${MPIEXEC_EXECUTABLE}
                 --case ${VERIFICATION_CASES}/shock_over_porous_box.toml
                 --workdir ${DRIVER_TEST_WORK}/ranks_shock_over_porous_box --ranks 1 2 3 ${RANKS_COMPARISON})
add_test(NAME driver_ranks_identical_thermally_perfect
         COMMAND ${VERIFICATION_PYTHON} ${DRIVER_TEST_SCRIPTS}/compare_ranks.py
                 --cfddem $<TARGET_FILE:cfddem> --mpiexec ${MPIEXEC_EXECUTABLE}
                 --case ${VERIFICATION_CASES}/shock_over_porous_box.toml
                 --workdir ${DRIVER_TEST_WORK}/ranks_thermally_perfect --ranks 1 2
                 --set gas.model=thermally_perfect --set numerics.flux=hllc --set numerics.limiter=van_leer
                 ${RANKS_COMPARISON})
add_test(NAME driver_ranks_identical_periodic
         COMMAND ${VERIFICATION_PYTHON} ${DRIVER_TEST_SCRIPTS}/compare_ranks.py
                 --cfddem $<TARGET_FILE:cfddem> --mpiexec ${MPIEXEC_EXECUTABLE}
                 --case ${VERIFICATION_CASES}/periodic_porous_drift.toml
                 --workdir ${DRIVER_TEST_WORK}/ranks_periodic --ranks 1 2 ${RANKS_COMPARISON})
# An ASan build cannot start under an address-space limit (its shadow memory needs terabytes).
set(BAD_INPUTS_OPTIONS "")
if(CFDDEM_SANITIZE MATCHES "address")
  set(BAD_INPUTS_OPTIONS --no-address-space-limit)
endif()
add_test(NAME driver_bad_inputs
         COMMAND ${VERIFICATION_PYTHON} ${DRIVER_TEST_SCRIPTS}/check_bad_inputs.py
                 --cfddem $<TARGET_FILE:cfddem> --mpiexec ${MPIEXEC_EXECUTABLE}
                 --workdir ${DRIVER_TEST_WORK}/bad_inputs ${BAD_INPUTS_OPTIONS})
# docs/case_file.md against the reader: every key it lists is read, every key read by name is listed.
add_test(NAME driver_case_file_doc
         COMMAND ${VERIFICATION_PYTHON} ${DRIVER_TEST_SCRIPTS}/check_case_file_doc.py
                 --cfddem $<TARGET_FILE:cfddem> --root ${CMAKE_SOURCE_DIR}
                 --workdir ${DRIVER_TEST_WORK}/case_file_doc)
# docs/outputs.md against a coupled run's files: the files, their CSV headers, summary.json's keys.
add_test(NAME driver_outputs_doc
         COMMAND ${VERIFICATION_PYTHON} ${DRIVER_TEST_SCRIPTS}/check_outputs_doc.py
                 --cfddem $<TARGET_FILE:cfddem> --root ${CMAKE_SOURCE_DIR}
                 --workdir ${DRIVER_TEST_WORK}/outputs_doc)
add_test(NAME driver_unphysical_run
         COMMAND ${VERIFICATION_PYTHON} ${DRIVER_TEST_SCRIPTS}/check_unphysical_run.py
                 --cfddem $<TARGET_FILE:cfddem> --mpiexec ${MPIEXEC_EXECUTABLE}
                 --case ${VERIFICATION_CASES}/vacuum_riemann.toml
                 --workdir ${DRIVER_TEST_WORK}/unphysical)
add_test(NAME driver_unphysical_run_2_ranks
         COMMAND ${VERIFICATION_PYTHON} ${DRIVER_TEST_SCRIPTS}/check_unphysical_run.py
                 --cfddem $<TARGET_FILE:cfddem> --mpiexec ${MPIEXEC_EXECUTABLE}
                 --case ${VERIFICATION_CASES}/vacuum_riemann.toml
                 --workdir ${DRIVER_TEST_WORK}/unphysical_2_ranks --ranks 2)
add_test(NAME driver_output_times
         COMMAND ${VERIFICATION_PYTHON} ${DRIVER_TEST_SCRIPTS}/check_output_times.py
                 --cfddem $<TARGET_FILE:cfddem> --case ${VERIFICATION_CASES}/vacuum_riemann.toml
                 --workdir ${DRIVER_TEST_WORK}/output_times)
set_tests_properties(driver_ranks_identical_shock_over_porous_box driver_ranks_identical_thermally_perfect
                     driver_ranks_identical_periodic driver_bad_inputs driver_unphysical_run
                     driver_unphysical_run_2_ranks driver_output_times driver_case_file_doc driver_outputs_doc
                     PROPERTIES TIMEOUT 300)

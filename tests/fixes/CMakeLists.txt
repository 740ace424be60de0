# Tests of liggghts_fixes/: correlations alone, the fixes inside LIGGGHTS (in-process, 1 and 2
# MPI ranks) and the liggghts_cfddem executable on the example scripts.
include(GoogleTest)
get_filename_component(CFDDEM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

add_executable(test_gas_models test_gas_models.cpp)
target_link_libraries(test_gas_models PRIVATE cfddem_gas_models GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_gas_models DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fixes)

add_executable(test_liggghts_fixes test_liggghts_fixes.cpp)
target_link_libraries(test_liggghts_fixes PRIVATE cfddem_liggghts_fixes GTest::gtest)
# TwoRanks.* only means something under mpirun: it runs as fixes.mpi_two_ranks below.
gtest_discover_tests(test_liggghts_fixes DISCOVERY_TIMEOUT 60 TEST_FILTER "-*TwoRanks.*" NO_PRETTY_VALUES
                     PROPERTIES LABELS fixes)

# The same scenarios on 2 ranks, compared inside the test with a 1-rank run of each.
add_test(NAME fixes.mpi_two_ranks
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --allow-run-as-root
                 --oversubscribe $<TARGET_FILE:test_liggghts_fixes> --gtest_filter=*TwoRanks.*)
set_tests_properties(fixes.mpi_two_ranks PROPERTIES LABELS fixes TIMEOUT 120)

# Example scripts of cases/liggghts_examples run by the executable (short runs via -var steps).
set(EXAMPLES ${CFDDEM_ROOT}/cases/liggghts_examples)
function(example_test name)
  add_test(NAME fixes.example.${name} COMMAND ${ARGN} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fixes.example.${name} PROPERTIES LABELS fixes TIMEOUT 60
                       FAIL_REGULAR_EXPRESSION "ERROR")
endfunction()
example_test(single_parcel_shock $<TARGET_FILE:liggghts_cfddem>
             -in ${EXAMPLES}/in.single_parcel_shock -var steps 500 -log none -echo none)
foreach(contact hooke_stiffness hertz hooke)
  example_test(curtain_2d_${contact} $<TARGET_FILE:liggghts_cfddem>
               -in ${EXAMPLES}/in.curtain_2d -var contact ${contact} -var steps 300
               -log none -echo none)
endforeach()
example_test(curtain_2d_two_ranks ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2
             --allow-run-as-root --oversubscribe $<TARGET_FILE:liggghts_cfddem>
             -in ${EXAMPLES}/in.curtain_2d -var steps 300 -log none -echo none)

# The fixes' pages against the fixes: every example line runs, and each style's keywords (from its
# "unknown keyword" error) are the ones its Syntax section documents.
add_test(NAME fixes.docs_match_the_fixes
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_fix_docs.py
                 $<TARGET_FILE:liggghts_cfddem> ${CFDDEM_ROOT}/docs)
set_tests_properties(fixes.docs_match_the_fixes PROPERTIES LABELS fixes TIMEOUT 120)

# Bad arguments: LIGGGHTS-style errors that name the fix and the argument.
set(BAD_ARGS_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/inputs/in.bad_argument)
# Arguments after `expected` go to liggghts_cfddem (e.g. -var units cgs).
function(bad_argument_test name line expected)
  add_test(NAME fixes.bad_argument.${name}
           COMMAND $<TARGET_FILE:liggghts_cfddem> -in ${BAD_ARGS_SCRIPT} -var bad "${line}"
                   -log none -echo none ${ARGN})
  set_tests_properties(fixes.bad_argument.${name} PROPERTIES LABELS fixes TIMEOUT 30
                       PASS_REGULAR_EXPRESSION "${expected}")
endfunction()
bad_argument_test(drag_law "fix drag all gas/drag gas law magic"
                  "Fix gas/drag \\(id drag\\): keyword 'law' expects ling")
bad_argument_test(drag_cap "fix drag all gas/drag gas phi_cap abc"
                  "Fix gas/drag \\(id drag\\): keyword 'phi_cap' expects a number, got 'abc'")
# `prandtl` takes a number or `gas`; a misspelt `gas` was said to want a number only.
bad_argument_test(heat_prandtl_word "fix heat all gas/heat/gunn gas cp 840 prandtl gass"
                  "Fix gas/heat/gunn \\(id heat\\): keyword 'prandtl' expects a number or 'gas', got 'gass'")
bad_argument_test(heat_cp_hexadecimal "fix heat all gas/heat/gunn gas cp 0x10 T0 300"
                  "Fix gas/heat/gunn \\(id heat\\): keyword 'cp' expects a number, got '0x10'")
bad_argument_test(drag_field "fix drag all gas/drag nosuchfield"
                  "Fix gas/drag \\(id drag\\): expects the ID of a gas/field/\\* fix defined before it as first argument, got 'nosuchfield'")
# An unknown last keyword is unknown (it was reported as lacking a value).
bad_argument_test(drag_unknown_last "fix drag all gas/drag gas bogus"
                  "Fix gas/drag \\(id drag\\): unknown keyword 'bogus' \\(this fix takes law, phi_cap, volume_fraction, every and on_update\\)")
bad_argument_test(heat_unknown_last "fix heat all gas/heat/gunn gas cp 840 bogus"
                  "Fix gas/heat/gunn \\(id heat\\): unknown keyword 'bogus'")
# The field ID left out: the error must say so, not blame the keyword after the first.
bad_argument_test(drag_field_missing "fix drag all gas/drag law ling phi_cap 0.3"
                  "Fix gas/drag \\(id drag\\): expects the ID of a gas/field/\\* fix defined before it as first argument, got 'law'")
bad_argument_test(heat_cp "fix heat all gas/heat/gunn gas T0 300"
                  "Fix gas/heat/gunn \\(id heat\\): keyword 'cp'")
bad_argument_test(heat_value "fix heat all gas/heat/gunn gas cp -3 T0 300"
                  "Fix gas/heat/gunn \\(id heat\\): keyword 'cp' expects a positive number")
bad_argument_test(refresh_on_update "fix pg all gas/pressure_gradient gas every 5 on_update maybe"
                  "Fix gas/pressure_gradient \\(id pg\\): keyword 'on_update' expects yes or no, got 'maybe'")
bad_argument_test(pgrad_extra "fix pg all gas/pressure_gradient gas extra"
                  "Fix gas/pressure_gradient \\(id pg\\): unknown keyword 'extra'")
bad_argument_test(field_missing "fix gas2 all gas/field/prescribed u 1 0 0 p 1e5"
                  "Fix gas/field/prescribed \\(id gas2\\): keywords 'u', 'p' and 'T' are required")
# A gas whose derived values under- or overflow (mu at T = 1e-300 K) gave the parcels NaN.
bad_argument_test(field_derived_value "fix gas2 all gas/field/prescribed u 1 0 0 p 1e5 T 1e-300"
                  "Fix gas/field/prescribed \\(id gas2\\): the gas's mu \\(given, or derived from p, T and the gas constants\\) is [0-9.e+-]+, not a finite number > 0")
bad_argument_test(field_nz "fix gas2 all gas/field/prescribed u 1 0 0 p 1e5 T 300 nz 0"
                  "Fix gas/field/prescribed \\(id gas2\\): keyword 'nz' expects a positive")
bad_argument_test(external_sample "fix ext2 all gas/field/external sample sometimes"
                  "Fix gas/field/external \\(id ext2\\): keyword 'sample' expects every_step or on_update")
# Two fixes of one style on the same parcels doubled the drag, or heated them twice.
bad_argument_test(drag_twice "if \"1 > 0\" then \"fix d1 all gas/drag gas\" \"fix d2 all gas/drag gas law stokes\""
                  "Fix gas/drag \\(id d2\\): acts on 1 parcels that fix 'd1' \\(also gas/drag\\) acts on")
bad_argument_test(heat_twice "if \"1 > 0\" then \"fix h1 all gas/heat/gunn gas cp 840 T0 300\" \"fix h2 all gas/heat/gunn gas cp 840\""
                  "Fix gas/heat/gunn \\(id h2\\): acts on 1 parcels that fix 'h1'")
# ... while two on disjoint groups (e.g. two drag laws for two particle types) run.
bad_argument_test(drag_twice_disjoint_groups_run "if \"1 > 0\" then \"create_atoms 1 single 0.005 0 0 units box\" \"set atom 2 diameter 0.0009 density 2460\" \"group first id 1\" \"group second id 2\" \"fix d1 first gas/drag gas\" \"fix d2 second gas/drag gas law stokes\""
                  "Loop time of")
# A per-parcel n_z <= 0 ran, giving the gas the opposite of the parcels' exchange.
bad_argument_test(nz_property_negative "if \"1 > 0\" then \"fix nzp all property/atom nzp scalar yes no no -5\" \"fix gas3 all gas/field/prescribed u 1 0 0 p 1e5 T 300 nz property nzp\" \"fix d3 all gas/drag gas3\""
                  "Fix gas/field/prescribed \\(id gas3\\): nz property 'nzp' must be a finite number > 0 for every parcel, and parcel 1's is not")
# A keyword given twice: the later value won without a word (nz twice doubled the exchange).
bad_argument_test(field_keyword_twice "fix gas2 all gas/field/prescribed u 1 0 0 p 1e5 T 300 nz 100 nz 200"
                  "Fix gas/field/prescribed \\(id gas2\\): keyword 'nz' given twice")
bad_argument_test(drag_keyword_twice "fix d3 all gas/drag gas every 5 law stokes every 10"
                  "Fix gas/drag \\(id d3\\): keyword 'every' given twice")
# A misspelt fix_modify keyword got LIGGGHTS' bare "Illegal fix_modify command".
bad_argument_test(fix_modify_unknown "if \"1 > 0\" then \"fix d3 all gas/drag gas\" \"fix_modify d3 reset_exchang\""
                  "Fix gas/drag \\(id d3\\): fix_modify: unknown keyword 'reset_exchang' \\(this fix takes reset_exchange")
# ... while LIGGGHTS' own fix_modify keyword still reaches LIGGGHTS.
bad_argument_test(fix_modify_energy_runs "if \"1 > 0\" then \"fix d3 all gas/drag gas\" \"fix_modify d3 energy yes\""
                  "Loop time of")
# A parcel without the sphere mass is named.
bad_argument_test(disc_mass_named "if \"1 > 0\" then \"set atom 1 mass 1e-9\" \"fix d3 all gas/drag gas\""
                  "Fix gas/drag \\(id d3\\): parcel 1 \\(and maybe others\\): its mass is not the sphere mass")
# Legal but most likely a mistake, so a warning (the run goes on): a fix on an empty group (it
# ran silently, acting on nothing) and on_update with a prescribed field (which no run updates).
bad_argument_test(empty_group_warned "if \"1 > 0\" then \"group nobody id 99\" \"fix d3 nobody gas/drag gas\""
                  "WARNING: Fix gas/drag \\(id d3\\): its group 'nobody' holds no parcel, so the fix acts on none.*Loop time of")
bad_argument_test(on_update_prescribed_warned "fix d3 all gas/drag gas every 5 on_update yes"
                  "WARNING: Fix gas/drag \\(id d3\\): keyword 'on_update yes' has no effect.*Loop time of")
# From a fuzzing round: a gas beyond what the correlations take (u = 1e200 m/s: Re = inf) gave
# the parcels NaN with exit 0; a Temp that is no temperature was integrated; fix_modify on a
# field fix got LIGGGHTS' bare "Illegal fix_modify command"; an underflowing number was "not a
# number".
bad_argument_test(drag_not_finite "if \"1 > 0\" then \"fix gas2 all gas/field/prescribed u 1e200 0 0 p 1e5 T 300\" \"fix d3 all gas/drag gas2\""
                  "Fix gas/drag \\(id d3\\) at step 0: parcel 1's drag coefficient K is inf, not a finite number")
bad_argument_test(heat_not_finite "if \"1 > 0\" then \"fix gas2 all gas/field/prescribed u 1e200 0 0 p 1e5 T 300\" \"fix h3 all gas/heat/gunn gas2 cp 840 T0 300\""
                  "Fix gas/heat/gunn \\(id h3\\) at step 0: parcel 1's heat conductance G is inf, not a finite number")
bad_argument_test(heat_temp_negative "if \"1 > 0\" then \"fix Temp all property/atom Temp scalar yes no no -50\" \"fix h3 all gas/heat/gunn gas cp 840\""
                  "Fix gas/heat/gunn \\(id h3\\): parcel 1 \\(and maybe others\\): its Temp is not a finite temperature > 0")
bad_argument_test(field_fix_modify "fix_modify gas reset_exchange"
                  "Fix gas/field/prescribed \\(id gas\\): fix_modify: unknown keyword 'reset_exchange'")
bad_argument_test(number_underflows "fix gas2 all gas/field/prescribed u 1 0 0 p 1e5 T 300 nz 5e-324"
                  "Fix gas/field/prescribed \\(id gas2\\): keyword 'nz': '5e-324' is not a finite number within the range of a double")
# Parcels inserted during a run into the groups of two gas/drag fixes got both drags: the check
# ran only at the set-up.
add_test(NAME fixes.bad_argument.twin_on_inserted_parcels
         COMMAND $<TARGET_FILE:liggghts_cfddem>
                 -in ${CMAKE_CURRENT_SOURCE_DIR}/inputs/in.inserted_into_two_drags -log none -echo none)
set_tests_properties(fixes.bad_argument.twin_on_inserted_parcels PROPERTIES LABELS fixes TIMEOUT 30
                     PASS_REGULAR_EXPRESSION "Fix gas/drag \\(id d2\\) at step [0-9]+: acts on 3 parcels that fix 'd1'")
# Other units were read as SI without a word.
bad_argument_test(units_cgs "fix d1 all gas/drag gas"
                  "Fix gas/field/prescribed \\(id gas\\): needs 'units si' \\(the script has 'units cgs'\\)"
                  -var units cgs)
bad_argument_test(external_unattached "fix d2 all gas/drag ext"
                  "no gas field attached")
# ... also on 2 ranks, one of which holds no parcel: it never samples the field, and the check
# made there only hung it.
add_test(NAME fixes.bad_argument.external_unattached_two_ranks
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --allow-run-as-root --oversubscribe
                 $<TARGET_FILE:liggghts_cfddem> -in ${BAD_ARGS_SCRIPT} -var bad "fix d2 all gas/drag ext"
                 -log none -echo none)
set_tests_properties(fixes.bad_argument.external_unattached_two_ranks PROPERTIES LABELS fixes
                     TIMEOUT 30 PASS_REGULAR_EXPRESSION "no gas field attached")
# LIGGGHTS read a directory given as its input script as an empty one and exited with 0.
add_test(NAME fixes.bad_argument.input_is_directory
         COMMAND $<TARGET_FILE:liggghts_cfddem> -in ${CMAKE_CURRENT_SOURCE_DIR}/inputs -log none)
set_tests_properties(fixes.bad_argument.input_is_directory PROPERTIES LABELS fixes TIMEOUT 30
                     PASS_REGULAR_EXPRESSION "ERROR: -in .*/inputs: is a directory, not an input script")
# A gas fix redefined between runs and a `run ... pre no` (no set-up): an error naming the fix,
# whether it leads the fixes' shared pass or follows in it.
foreach(redefined drag pg gas)
  if(redefined STREQUAL "drag")
    set(line "fix drag all gas/drag gas law stokes")
    set(expected "Fix gas/drag \\(id drag\\): was defined after the set-up")
  elseif(redefined STREQUAL "gas")
    # The field fix itself: the gas fixes kept a pointer to the deleted one (a crash under ASan).
    set(line "fix gas all gas/field/prescribed u 0 0 0 p 308900 T 600")
    set(expected "Fix gas/drag \\(id drag\\): its gas field fix 'gas' was redefined after the set-up")
  else()
    set(line "fix pg all gas/pressure_gradient gas every 2")
    set(expected "Fix gas/pressure_gradient \\(id pg\\): was defined after the set-up")
  endif()
  add_test(NAME fixes.bad_argument.redefined_without_setup_${redefined}
           COMMAND $<TARGET_FILE:liggghts_cfddem>
                   -in ${CMAKE_CURRENT_SOURCE_DIR}/inputs/in.redefined_without_setup
                   -var redefine "${line}" -log none -echo none)
  set_tests_properties(fixes.bad_argument.redefined_without_setup_${redefined} PROPERTIES
                       LABELS fixes TIMEOUT 30
                       PASS_REGULAR_EXPRESSION "${expected}")
endforeach()
# Other changes the same script makes (arguments after `expected` go to liggghts_cfddem).
function(between_runs_test name expected)
  add_test(NAME fixes.bad_argument.${name}
           COMMAND $<TARGET_FILE:liggghts_cfddem>
                   -in ${CMAKE_CURRENT_SOURCE_DIR}/inputs/in.redefined_without_setup
                   -log none -echo none ${ARGN})
  set_tests_properties(fixes.bad_argument.${name} PROPERTIES LABELS fixes TIMEOUT 30
                       PASS_REGULAR_EXPRESSION "${expected}")
endfunction()
# After an unfix, `run ... pre no` calls LIGGGHTS' stale list of fixes: the gas fixes were
# silently left out of the step (frozen velocities and temperatures, exit 0).
between_runs_test(unfixed_without_setup
                  "Fix gas/drag \\(id drag\\): did not act during the run that just ended"
                  -var redefine "unfix gas")
# `set ... Temp` between runs has no set-up to check it: -50 K was integrated.
between_runs_test(temp_set_without_setup
                  "Fix gas/heat/gunn \\(id heat\\): parcel 1 \\(and maybe others\\): its Temp is not a finite temperature"
                  -var redefine "set atom 1 property/atom Temp -50")
# rRESPA never calls post_force: the fixes acted on nothing, without a word.
between_runs_test(respa "Fix gas/drag \\(id drag\\): does not work with run_style respa"
                  -var run_style "respa 2 2" -var redefine "thermo 10")
# n_z = 1e308 made the heat sum inf in thermo, with exit 0.
between_runs_test(sums_overflow "Fix gas/heat/gunn \\(id heat\\): its exchange sum Q \\(f_heat\\[1\\]\\) is not a finite number"
                  -var nz 1e308 -var redefine "thermo 10")

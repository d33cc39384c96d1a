# Quick regression variants of the dam_break, vibrated_gravity and sloshing
# cases (tools/cases/*.py, BENCHMARKS.md), each against the acceptance of its
# module.  Together they take well under three minutes on two cores.
set(MPSDEM_CASES_B_ENV "MPSDEM_BUILD=${CMAKE_BINARY_DIR}")
add_test(NAME regression_dam_break_quick
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/validate dam_break --quick)
add_test(NAME regression_vibrated_gravity_quick
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/validate vibrated_gravity --quick)
add_test(NAME regression_vibrated_gravity_quick_wendland
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/validate vibrated_gravity --quick
                 --kernel wendland)
add_test(NAME regression_sloshing_quick
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/validate sloshing --quick)
set_tests_properties(regression_dam_break_quick regression_vibrated_gravity_quick
  regression_vibrated_gravity_quick_wendland regression_sloshing_quick
  PROPERTIES ENVIRONMENT "${MPSDEM_CASES_B_ENV}" TIMEOUT 300)
# dam_break_ko at its full resolution to t = 0.4 s, past the run-up jet on
# the right wall that used to leave the box at 0.36 s (about 15 s)
add_test(NAME regression_dam_break_ko_t04
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/validate dam_break_ko --set t_end=0.4
                 --tag lammps-np1-t0.4)
set_tests_properties(regression_dam_break_ko_t04 PROPERTIES ENVIRONMENT "${MPSDEM_CASES_B_ENV}" TIMEOUT 300)
# tools/validate dam_break_ko derives dt from the Courant number: a --set cfl
# reaches it (dt = 0.4 l0 / sqrt(4 g a) at res 18), a cfl with a dt is refused
add_test(NAME validate_dam_break_ko_cfl
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/validate dam_break_ko --quick --set cfl=0.4
                 --set t_end=0.003 --tag lammps-np1-cfl0.4-quick)
add_test(NAME validate_dam_break_ko_cfl_and_dt
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/validate dam_break_ko --quick --set cfl=0.4
                 --set dt=1e-4 --set t_end=0.003 --tag lammps-np1-cfl-dt-quick)
set_tests_properties(validate_dam_break_ko_cfl PROPERTIES ENVIRONMENT "${MPSDEM_CASES_B_ENV}" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "\"dt\": 0\\.00135549")
set_tests_properties(validate_dam_break_ko_cfl_and_dt PROPERTIES ENVIRONMENT "${MPSDEM_CASES_B_ENV}" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "takes --set dt=\\.\\.\\. or --set cfl=\\.\\.\\., not both")

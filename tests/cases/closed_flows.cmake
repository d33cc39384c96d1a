# flows without a free surface (tests/closed): the singular PPE on a fully
# periodic square and a filled tank, 1 and 2 ranks, both hosts
foreach(geometry periodic enclosed)
  foreach(host lammps liggghts)
    add_test(NAME closed_${geometry}_${host}
             COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/closed/check.py ${geometry} ${host})
    set_tests_properties(closed_${geometry}_${host} PROPERTIES
      ENVIRONMENT "MPSDEM_BUILD=${CMAKE_BINARY_DIR}" TIMEOUT 300)
  endforeach()
endforeach()
add_test(NAME closed_channel_pzero_lammps
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/closed/check.py pzero lammps)
set_tests_properties(closed_channel_pzero_lammps PROPERTIES
  ENVIRONMENT "MPSDEM_BUILD=${CMAKE_BINARY_DIR}" TIMEOUT 300)
# the quick cases: a channel (wall slip) and the cavity (a closed flow with a moving lid)
set(MPSDEM_VALIDATE_CLOSED /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/validate)
add_test(NAME regression_channel_quick COMMAND ${MPSDEM_VALIDATE_CLOSED} channel --quick)
add_test(NAME regression_channel_quick_liggghts_np2
         COMMAND ${MPSDEM_VALIDATE_CLOSED} channel --quick --host liggghts --np 2)
add_test(NAME regression_cavity_quick COMMAND ${MPSDEM_VALIDATE_CLOSED} cavity --quick)
add_test(NAME regression_cavity_quick_liggghts_np2
         COMMAND ${MPSDEM_VALIDATE_CLOSED} cavity --quick --host liggghts --np 2)
set_tests_properties(regression_channel_quick regression_channel_quick_liggghts_np2
  regression_cavity_quick regression_cavity_quick_liggghts_np2 PROPERTIES
  ENVIRONMENT "MPSDEM_BUILD=${CMAKE_BINARY_DIR}" TIMEOUT 600)

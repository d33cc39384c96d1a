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

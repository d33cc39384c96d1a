# fix mps/open (doc/fix_mps_open.rst): the zone arithmetic alone, a uniform
# channel with inflow and outflow on both hosts, 1 and 2 ranks each, and the
# error messages.
add_executable(test_open_boundary ${CMAKE_CURRENT_SOURCE_DIR}/open/test_open_boundary.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)
target_link_libraries(test_open_boundary PRIVATE mpsdem_numerics GTest::gtest)
add_test(NAME open_boundary_numerics COMMAND test_open_boundary)
set_tests_properties(open_boundary_numerics PROPERTIES TIMEOUT 60)
# the channel with the input's scheme, and with the default scheme, standard
# MPS (it broke up at step 296 before the outlet moved only velocities)
foreach(host lammps liggghts)
  add_test(NAME open_channel_${host}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/open/check.py channel ${host})
  add_test(NAME open_channel_default_scheme_${host}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/open/check.py channel ${host} MPS)
  set_tests_properties(open_channel_${host} open_channel_default_scheme_${host} PROPERTIES
    ENVIRONMENT "MPSDEM_BUILD=${CMAKE_BINARY_DIR}" TIMEOUT 900)
endforeach()
add_test(NAME open_errors COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/open/check.py errors)
set_tests_properties(open_errors PROPERTIES ENVIRONMENT "MPSDEM_BUILD=${CMAKE_BINARY_DIR}" TIMEOUT 300)
# examples/karman's quick variant (the start-up, 0.5 s): LIGGGHTS on 2 ranks
add_test(NAME open_karman_quick_liggghts_np2
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/open/check.py karman liggghts 2)
set_tests_properties(open_karman_quick_liggghts_np2 PROPERTIES
  ENVIRONMENT "MPSDEM_BUILD=${CMAKE_BINARY_DIR}" TIMEOUT 600)
# a dump sorted by id set up while the ids were 1..N and written when the
# count is back at N after creations and deletions (LAMMPS reordered in place
# and wrote past its array; LIGGGHTS for symmetry)
foreach(host lammps liggghts)
  add_test(NAME open_dump_sort_${host}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/open/check.py dump_sort ${host})
  set_tests_properties(open_dump_sort_${host} PROPERTIES
    ENVIRONMENT "MPSDEM_BUILD=${CMAKE_BINARY_DIR}" TIMEOUT 600)
endforeach()
# examples/karman past its start-up, to t = 1 s: the outflow zone used to
# pile the fluid up and stop the run at t = 0.68 s (doc/fix_mps_open.rst)
foreach(run "lammps;1" "liggghts;2")
  list(GET run 0 host)
  list(GET run 1 np)
  add_test(NAME open_karman_outlet_${host}_np${np}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/open/check.py karman_outlet ${host} ${np})
  set_tests_properties(open_karman_outlet_${host}_np${np} PROPERTIES
    ENVIRONMENT "MPSDEM_BUILD=${CMAKE_BINARY_DIR}" TIMEOUT 900)
endforeach()

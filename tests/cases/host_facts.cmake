# host facts behind the rigid-body and contact rules of doc/coupling.md, measured on
# the plain hosts (no package needed); see tests/host_facts/README.md
foreach(fact inertia fix_order exclusions ghost_mass gate_mass multisphere)
  add_test(NAME host_fact_${fact}
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/host_facts/check.py ${fact})
  set_tests_properties(host_fact_${fact} PROPERTIES TIMEOUT 120)
endforeach()

# The dry collapse of the cylinder stack (tools/cases/cylinders_dry.py,
# examples/cylinders_dry): the quick variant under plain liggghts and
# liggghts_mps must write byte-identical dumps, and all three runs (with
# lmp_mps) keep the 33 cylinders in the tank (tests/coupled_dry/check.py, a
# few seconds); single contacts of the same inputs agree across the hosts
# (restitution, wall stiffness, rolling; tests/coupled_dry/contacts.py).
set(MPSDEM_COUPLED_DRY_ENV "MPSDEM_BUILD=${CMAKE_BINARY_DIR}")
add_test(NAME coupled_dry_quick
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/coupled_dry/check.py)
add_test(NAME coupled_dry_contacts
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/coupled_dry/contacts.py --check)
set_tests_properties(coupled_dry_quick coupled_dry_contacts
  PROPERTIES ENVIRONMENT "${MPSDEM_COUPLED_DRY_ENV}" TIMEOUT 120)

# The sanitize subset (label sanitize, configured with -DIBD_SANITIZE=ON; .ci/run builds it in
# build-sanitize): core unit tests, the argument parser, the embedded fix, and decks that move
# per-atom records through exchange and restart, all built with -fsanitize=address,undefined.
# With the fuzz tests of tests/liggghts (labelled sanitize there). Included from
# tests/liggghts/CMakeLists.txt, whose variables (run, work; exe and decks from tests/) it uses.
# The environment, sanitize_env, is the parent's (leaks off, UBSan halts).
set(sanitize_tests)
foreach(t test_geometry test_operator test_contact test_economy test_fix_args test_embedded)
  if(TARGET ${t})
    add_test(NAME sanitize.${t} COMMAND ${t})
    list(APPEND sanitize_tests sanitize.${t})
  endif()
endforeach()
# Exchange between ranks (insertions, deletions, lost atoms): every record packed and checked.
add_test(NAME sanitize.poured_ledger_np2
         COMMAND ${run} ledger ${exe} --deck ${decks}/in.poured_bed --work ${work}/sanitize_poured --np 2 --tol 1e-10)
# Open contacts written with np 2, read with np 1: the contact block through restart.
add_test(NAME sanitize.contacts_restart
         COMMAND ${IBD_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/tests/contacts/run_contacts.py restart ${exe}
                 --deck ${decks}/in.contact_restart --work ${work}/sanitize_contact_restart --np 2)
list(APPEND sanitize_tests sanitize.poured_ledger_np2 sanitize.contacts_restart)
set_tests_properties(${sanitize_tests} PROPERTIES LABELS sanitize TIMEOUT 300 ENVIRONMENT "${sanitize_env}")

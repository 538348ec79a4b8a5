# The shared test helpers' own tests.
vts_add_test(test_doubles_test)

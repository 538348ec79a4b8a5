# Tests of the documentation.
# No file names the spec folder outside the repository; every docs/<name>.md §N pointer resolves.
add_test(NAME docs_self_contained
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/self_contained_test.py
                 --root ${PROJECT_SOURCE_DIR})
# The README's "start the service and drive it" block, run verbatim.
add_test(NAME readme_service_lines
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_service_lines_test.py
                 --readme ${PROJECT_SOURCE_DIR}/README.md --repo ${PROJECT_SOURCE_DIR}
                 --bin_dir $<TARGET_FILE_DIR:vts-server> --workdir ${CMAKE_BINARY_DIR}/tests/service_runs)
set_tests_properties(readme_service_lines PROPERTIES TIMEOUT ${vts_service_timeout}
                     ENVIRONMENT VTS_TIMEOUT_SCALE=${VTS_TEST_TIMEOUT_SCALE})

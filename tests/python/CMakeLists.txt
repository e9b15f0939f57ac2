# Tests of the Python package uvdpy (clients/python), by Debian's Python. Labelled python too:
# the sanitizer step (-LE python) cannot load a sanitized extension into an unsanitized
# interpreter. Its e2e test (uvdd on the bus) is tests/e2e's python_decomposes_streams_and_follows.
set(python_test_dir ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME python_decompose_equals_uvd_decompose
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/decompose_test.py ${UVD_PYTHON_DIR}
                 $<TARGET_FILE:uvd> ${python_test_dir}/decompose)
add_test(NAME python_imports_beside_the_authors_uvd
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/side_by_side_test.py
                 ${UVD_PYTHON_DIR} ${python_test_dir}/side_by_side)
add_test(NAME python_client_waits_release_the_gil
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/client_test.py ${UVD_PYTHON_DIR})
add_test(NAME python_message_decode_checks_counts
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/message_decode_test.py
                 ${UVD_PYTHON_DIR})
set_tests_properties(python_decompose_equals_uvd_decompose python_imports_beside_the_authors_uvd
                     python_client_waits_release_the_gil python_message_decode_checks_counts
                     PROPERTIES LABELS python TIMEOUT 120)

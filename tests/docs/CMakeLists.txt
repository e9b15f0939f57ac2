# Tests of docs/ and README.md: every relative link resolves, every generated option table
# (docs/options.md) is what its program's --help-markdown prints (deploy/gen_docs_options.sh),
# no shell command loses an environment assignment to its $(...), and the README's Python
# install commands work as written in a fresh shell (issue 22).
add_test(NAME docs_links_resolve
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_option_tables_match_programs
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/gen_docs_options.sh --check ${CMAKE_BINARY_DIR}/bin)
add_test(NAME docs_shell_commands_keep_their_environment
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_shell_env.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links_resolve docs_option_tables_match_programs
                     docs_shell_commands_keep_their_environment PROPERTIES TIMEOUT 60)
# The README's Python block in a clean `env -i` shell against this build: `cmake --install`
# staged with DESTDIR, into a temporary prefix, and not at all (check_python_install.py). Label
# python: it loads uvdpy; serial: `cmake --install` writes the build's install_manifest.txt.
add_test(NAME docs_python_install_commands_work_in_a_fresh_shell
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_python_install.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/python_install)
set_tests_properties(docs_python_install_commands_work_in_a_fresh_shell PROPERTIES
                     LABELS python TIMEOUT 300 RUN_SERIAL TRUE)

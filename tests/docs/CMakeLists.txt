# Tests of docs/ and README.md: every relative link resolves, every generated option table
# (docs/options.md) is what its program's --help-markdown prints (deploy/gen_docs_options.sh),
# and no shell command loses an environment assignment to its $(...) (issue 22).
add_test(NAME docs_links_resolve
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_option_tables_match_programs
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/gen_docs_options.sh --check ${CMAKE_BINARY_DIR}/bin)
add_test(NAME docs_shell_commands_keep_their_environment
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_shell_env.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links_resolve docs_option_tables_match_programs
                     docs_shell_commands_keep_their_environment PROPERTIES TIMEOUT 60)

# Tests of docs/: every generated option table (docs/options.md) is what its program's
# --help-markdown prints (deploy/gen_docs_options.sh).
add_test(NAME docs_option_tables_match_programs
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/gen_docs_options.sh --check ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(docs_option_tables_match_programs PROPERTIES TIMEOUT 60)

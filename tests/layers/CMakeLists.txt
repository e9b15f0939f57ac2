# The layer table (layers.txt) and its check: every #include of the tree follows the table
# (no build needed, Python only); the check itself fails on planted wrong-way includes.
set(UVD_PUBLIC_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
add_test(NAME layers_includes_follow_the_table
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR}
                 --public-include ${UVD_PUBLIC_INCLUDE_DIR})
add_test(NAME layers_check_catches_wrong_way_includes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.sh ${PROJECT_SOURCE_DIR}
                 ${UVD_PUBLIC_INCLUDE_DIR})
set_tests_properties(layers_includes_follow_the_table layers_check_catches_wrong_way_includes
                     PROPERTIES TIMEOUT 60)

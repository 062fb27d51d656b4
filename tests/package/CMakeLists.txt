# Builds an external project against the installed package (needs every tool built first).
add_test(NAME package_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(package_consumer PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

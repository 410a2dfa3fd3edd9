# No library function longer than the bar (lines from its opening to its
# closing brace): a long function is split where its steps are.
set(MICROCOMP_MAX_FUNCTION_LINES 120 CACHE STRING "Longest function body allowed in the libraries")
add_executable(function_length function_length.cpp)
microcomp_set_warnings(function_length)
file(GLOB_RECURSE library_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/core/*.hpp ${PROJECT_SOURCE_DIR}/physics/*.hpp
     ${PROJECT_SOURCE_DIR}/meshes/*.[ch]pp ${PROJECT_SOURCE_DIR}/fem/*.[ch]pp
     ${PROJECT_SOURCE_DIR}/cfd/*.[ch]pp ${PROJECT_SOURCE_DIR}/fit/*.[ch]pp
     ${PROJECT_SOURCE_DIR}/lumped/*.[ch]pp ${PROJECT_SOURCE_DIR}/pipeline/*.[ch]pp)
add_test(NAME style.function_length
         COMMAND function_length ${MICROCOMP_MAX_FUNCTION_LINES} ${library_sources})
set_tests_properties(style.function_length PROPERTIES LABELS unit)

# Every relative link of the Markdown files and every Markdown file a source comment
# names exists (validation.md is the report validate writes).
add_executable(link_check link_check.cpp)
microcomp_set_warnings(link_check)
add_test(NAME style.link_check COMMAND link_check ${PROJECT_SOURCE_DIR} validation.md)
set_tests_properties(style.link_check PROPERTIES LABELS unit)

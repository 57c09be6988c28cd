# ihm_add_test(NAME <name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
# One GoogleTest executable per test file, registered with CTest under the given labels
# (default: unit).
function(ihm_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest_main ihm_warnings)
  target_compile_definitions(${ARG_NAME} PRIVATE
    IHM_SOURCE_ROOT="${IHM_SOURCE_ROOT}"
    IHM_BINARY_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_test(NAME ${ARG_NAME} COMMAND ${ARG_NAME})
  set_tests_properties(${ARG_NAME} PROPERTIES LABELS "${ARG_LABELS}")
  ihm_private_tmpdir(${ARG_NAME})
endfunction()

# A test's temporary files go to a folder of its own in this build (TMPDIR, which
# std::filesystem::temp_directory_path and mktemp honour), so two builds testing on one machine,
# or a test and a run by hand, never write the same /tmp file.
function(ihm_private_tmpdir test_name)
  set(dir "${CMAKE_BINARY_DIR}/test-tmp/${test_name}")
  file(MAKE_DIRECTORY "${dir}")
  set_property(TEST ${test_name} APPEND PROPERTY ENVIRONMENT_MODIFICATION "TMPDIR=set:${dir}")
endfunction()

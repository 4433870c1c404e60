# Test tiers (CTest labels): unit, app (the real hfdib binary), validation (short physics cases
# that write build/validation/summary.csv), long (full-resolution validation; not in CI).
add_library(hfdib_test_support STATIC support/ValidationSummary.cc)
target_include_directories(hfdib_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hfdib_test_support PRIVATE
  HFDIB_VALIDATION_DIR="${PROJECT_BINARY_DIR}/validation"
  HFDIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(hfdib_test_support PUBLIC fmt::fmt GTest::gtest GTest::gtest_main)

# hfdib_add_test(NAME name LABEL label SOURCES ... [LIBS ...] [TIMEOUT s] [FILTER gtest-filter])
function(hfdib_add_test)
  cmake_parse_arguments(T "" "NAME;LABEL;TIMEOUT;FILTER;TESTNAME" "SOURCES;LIBS" ${ARGN})
  if(NOT TARGET ${T_NAME})
    add_executable(${T_NAME} ${T_SOURCES})
    target_link_libraries(${T_NAME} PRIVATE hfdib_test_support ${T_LIBS})
  endif()
  set(args)
  set(testName ${T_NAME})
  if(T_FILTER)
    set(args --gtest_filter=${T_FILTER})
    set(testName ${T_NAME}.${T_LABEL})
  endif()
  if(T_TESTNAME)  # several filtered entries of one binary with the same label
    set(testName ${T_TESTNAME})
  endif()
  add_test(NAME ${testName} COMMAND ${T_NAME} ${args} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${testName} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT})
endfunction()

add_subdirectory(engine)
add_subdirectory(geometry)
add_subdirectory(solvers)
add_subdirectory(app)
add_subdirectory(validation)
add_subdirectory(fuzz)

# Python helpers of the scripts/ folder (the rheology correlations against the reference tables).
add_test(NAME scripts_rheology_models
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_rheology_models.py)
set_tests_properties(scripts_rheology_models PROPERTIES LABELS unit TIMEOUT 60)

# The layer rules (scripts/check_layers.py): a forbidden #include fails CI.
add_test(NAME layers_include_rules
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layers_include_rules PROPERTIES LABELS unit)

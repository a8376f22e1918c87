find_package(GTest REQUIRED)
include(GoogleTest)

# ocp_test(<name> [libs...]): builds tests/<name>.cpp into a GoogleTest executable run by CTest.
function(ocp_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ocp_tasks ocp_solvers GTest::gtest_main ocp_warnings ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

ocp_test(second_order_jet_test)
ocp_test(integrator_test)
ocp_test(problem_test)
ocp_test(finite_difference_test)
ocp_test(task_derivatives_test)
ocp_test(box_qp_test)
ocp_test(shooting_form_test)
ocp_test(pddp_test)
ocp_test(pddp_allocation_test)
ocp_test(transcription_form_test)
ocp_test(ipopt_test)
ocp_test(sqp_test)
ocp_test(reference_problems_test)

# An outside CMake project that finds the installed package and defines its own task.
add_test(NAME outside_project_builds_against_installed_package
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/outside_project_work
                 -DSANITIZE=${OCP_SANITIZE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/outside_project/run_outside_project.cmake)
set_tests_properties(outside_project_builds_against_installed_package PROPERTIES TIMEOUT 600)

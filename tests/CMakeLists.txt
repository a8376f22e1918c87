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
ocp_test(augmented_lagrangian_test)
ocp_test(nlopt_test)

# An outside CMake project that finds the installed package and defines its own task.
add_test(NAME outside_project_builds_against_installed_package
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/outside_project_work
                 -DSANITIZE=${OCP_SANITIZE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/outside_project/run_outside_project.cmake)
set_tests_properties(outside_project_builds_against_installed_package PROPERTIES TIMEOUT 600)

# The command line: listing, a solve, and a bad input that must exit non-zero with a reason.
if(TARGET ocpbench)
  add_test(NAME cli_lists_every_task COMMAND ocpbench list)
  set_tests_properties(cli_lists_every_task PROPERTIES PASS_REGULAR_EXPRESSION "switched_lq")
  add_test(NAME cli_solves_lqr COMMAND ocpbench solve --task lqr --solver ddp)
  set_tests_properties(cli_solves_lqr PROPERTIES PASS_REGULAR_EXPRESSION "ddp: converged after 1 iterations")
  # Exit code 2 and a one-line reason naming the bad value (a crash would not pass).
  foreach(case "unknown_task;--task;segway;unknown task 'segway'" "unknown_solver;--solver;newton;unknown solver 'newton'")
    list(GET case 0 name)
    list(GET case 1 flag)
    list(GET case 2 value)
    list(GET case 3 message)
    add_test(NAME cli_rejects_${name}
             COMMAND sh -c "out=$($<TARGET_FILE:ocpbench> solve ${flag} ${value} 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q \"${message}\"")
  endforeach()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# ocp_test(<name> [libs...]): builds tests/<name>.cpp into a GoogleTest executable run by CTest.
function(ocp_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ocp_tasks ocp_solvers GTest::gtest_main ocp_warnings ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

ocp_test(second_order_jet_test)
ocp_test(hessian_tape_test)
ocp_test(integrator_test)
ocp_test(running_cost_test)
ocp_test(free_final_time_test)
ocp_test(time_varying_test)
ocp_test(problem_test)
ocp_test(finite_difference_test)
ocp_test(task_derivatives_test)
ocp_test(box_qp_test)
ocp_test(filter_line_search_test)
ocp_test(shooting_form_test)
ocp_test(pddp_test)
ocp_test(regularization_schedule_test)
ocp_test(pddp_gradient_test)
ocp_test(pddp_multiple_shooting_test)
ocp_test(pddp_allocation_test)
ocp_test(stage_pool_test)
ocp_test(backward_pass_fixed_test)
ocp_test(transcription_form_test)
ocp_test(kkt_residual_test)
ocp_test(integration_error_test)
ocp_test(ipopt_test)
ocp_test(sqp_test)
ocp_test(status_rule_test)
ocp_test(reference_problems_test)
ocp_test(augmented_lagrangian_test)
ocp_test(terminal_inequality_test)
ocp_test(stage_state_bounds_test)
ocp_test(nlopt_test)
ocp_test(switching_time_test)
ocp_test(least_squares_test)
ocp_test(estimation_tasks_test)
target_compile_definitions(estimation_tasks_test PRIVATE OCPBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
ocp_test(adaptive_mpc_test ocp_mpc)
ocp_test(moving_horizon_estimator_test ocp_mpc)
ocp_test(ant_test ocp_mpc)

# An outside CMake project that finds the installed package and defines its own task.
add_test(NAME outside_project_builds_against_installed_package
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/outside_project_work
                 -DSANITIZE=${OCP_SANITIZE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/outside_project/run_outside_project.cmake)
set_tests_properties(outside_project_builds_against_installed_package PROPERTIES TIMEOUT 600)
# The same project compiled with the build machine's full SIMD set (AVX, AVX-512 where present),
# which the library is not: the exported Eigen alignment settings keep the two compatible.
add_test(NAME outside_project_with_march_native
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/outside_project_native_work
                 -DSANITIZE=${OCP_SANITIZE} -DEXTRA_FLAGS=-march=native
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/outside_project/run_outside_project.cmake)
set_tests_properties(outside_project_with_march_native PROPERTIES TIMEOUT 600)

# The command line: listing, a solve, and bad input that must exit 2 with a one-line reason.
if(TARGET ocpbench)
  ocp_test(cli_test ocpbench_cli)
  ocp_test(cli_process_test ocpbench_cli)
  ocp_test(convergence_study_test ocpbench_cli)
  target_compile_definitions(cli_process_test PRIVATE OCPBENCH_BINARY="$<TARGET_FILE:ocpbench>")
  add_dependencies(cli_process_test ocpbench)
  add_test(NAME cli_lists_every_task_and_solver COMMAND ocpbench list)
  set_tests_properties(cli_lists_every_task_and_solver PROPERTIES PASS_REGULAR_EXPRESSION "switched_lq.*bilevel-bobyqa")
  add_test(NAME cli_solves_lqr COMMAND ocpbench solve --task lqr --solver ddp)
  set_tests_properties(cli_solves_lqr PROPERTIES PASS_REGULAR_EXPRESSION "ddp: converged after 1 iterations")
  # name | arguments | expected message. Exit code 2 and the message (a crash would not pass).
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/malformed_plan.yaml "output: x.csv\nruns:\n  - task: lqr\n    solvers: [ddp\n")
  set(cli_bad_inputs
      "unknown_task|solve --task segway|unknown task 'segway'"
      "unknown_solver|solve --solver newton|unknown solver 'newton'"
      "unknown_option|solve --task lqr --solver ddp --set ddp.tolx=1|unknown option 'tolx' for solver ddp"
      "bad_value|solve --task lqr --solver ipopt --set ipopt.tolerance=small|'small' is not a number"
      "malformed_plan|plan ${CMAKE_CURRENT_BINARY_DIR}/malformed_plan.yaml|malformed_plan.yaml:4:"
      "shard_out_of_range|plan ${PROJECT_SOURCE_DIR}/bench/plans/default.yaml --shard 3/2|out of range"
      "unwritable_output|run --task lqr --solver ddp --out /etc/hostname/dir/x.csv -q|cannot create the folder"
      "bad_horizon|run --task lqr --solver ddp --horizon 10,x --out x.csv|'x' is not a non-negative integer")
  foreach(case IN LISTS cli_bad_inputs)
    string(REPLACE "|" ";" fields "${case}")
    list(GET fields 0 name)
    list(GET fields 1 arguments)
    list(GET fields 2 message)
    add_test(NAME cli_rejects_${name}
             COMMAND sh -c "out=$($<TARGET_FILE:ocpbench> ${arguments} 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -qF \"${message}\"")
  endforeach()
  # The README's Slurm recipe on a private single-node Slurm (tests/slurm/cluster_test.sh):
  # skipped, saying why, where Slurm or munge is absent.
  add_test(NAME slurm_sharded_plan_on_a_private_cluster
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/cluster_test.sh $<TARGET_FILE:ocpbench>)
  set_tests_properties(slurm_sharded_plan_on_a_private_cluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 )
endif()

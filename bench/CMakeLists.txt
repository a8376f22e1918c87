# The CLI's pieces as a library (plan files, the plan runner, the result tables), so the tests
# can drive them without a process per case.
string(TOUPPER "${CMAKE_BUILD_TYPE}" OCP_BUILD_TYPE_UPPER)
set(OCPBENCH_FLAGS_TEXT "${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${OCP_BUILD_TYPE_UPPER}}")
string(STRIP "${OCPBENCH_FLAGS_TEXT}" OCPBENCH_FLAGS_TEXT)
configure_file(cli/build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.h @ONLY)
add_library(ocpbench_cli STATIC cli/atomic_file.cpp cli/benchmark_plan.cpp cli/convergence_study.cpp cli/initialization.cpp cli/plan_runner.cpp cli/results_csv.cpp cli/shard_merge.cpp)
target_include_directories(ocpbench_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ocpbench_cli PUBLIC ocp_tasks ocp_solvers PRIVATE ocp_warnings)

add_executable(ocpbench ocpbench_main.cpp)
target_link_libraries(ocpbench PRIVATE ocpbench_cli CLI11::CLI11 ocp_warnings)

add_executable(derivatives_benchmark derivatives_benchmark.cpp)
target_link_libraries(derivatives_benchmark PRIVATE ocp_tasks ocp_warnings)

add_executable(pddp_backward_benchmark pddp_backward_benchmark.cpp)
target_link_libraries(pddp_backward_benchmark PRIVATE ocp_tasks ocp_solvers ocp_warnings)

add_executable(pddp_scaling pddp_scaling.cpp)
target_link_libraries(pddp_scaling PRIVATE ocp_tasks ocp_solvers ocp_warnings)


add_executable(sto_report sto_report.cpp)
target_link_libraries(sto_report PRIVATE ocp_tasks ocp_solvers ocp_warnings)

add_executable(adaptive_mpc_benchmark adaptive_mpc_benchmark.cpp)
target_link_libraries(adaptive_mpc_benchmark PRIVATE ocp_mpc ocp_warnings)

add_executable(closed_loop_data closed_loop_data.cpp)
target_link_libraries(closed_loop_data PRIVATE ocp_mpc ocp_warnings)

add_executable(ocpbench ocpbench_main.cpp)
target_link_libraries(ocpbench PRIVATE ocp_tasks ocp_solvers CLI11::CLI11 ocp_warnings)

find_package(benchmark REQUIRED)
add_executable(derivatives_benchmark derivatives_benchmark.cpp)
target_link_libraries(derivatives_benchmark PRIVATE ocp_tasks benchmark::benchmark ocp_warnings)

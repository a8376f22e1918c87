# A user's project: it defines its own task with ocpbench's public headers.
cmake_minimum_required(VERSION 3.18)
project(my_ocp_task LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ocpbench REQUIRED)
add_executable(my_task main.cpp)
target_link_libraries(my_task PRIVATE ocpbench::ocp ocpbench::tasks ocpbench::solvers)
# README's free-final-time example (integrated running cost, terminal inequality).
add_executable(free_final_time_task free_final_time_task.cpp)
target_link_libraries(free_final_time_task PRIVATE ocpbench::ocp ocpbench::solvers)

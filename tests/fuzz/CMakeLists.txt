# libFuzzer targets for the CLI's parsers (plan files, --set settings, result CSVs), built with
# clang, -fsanitize=fuzzer,address,undefined. A project of its own, so the solver stack is not
# rebuilt with clang: the parsers need only the CLI's plan / CSV code and the report types.
# scripts/fuzz.sh configures it into build-fuzz/ and runs every target.
cmake_minimum_required(VERSION 3.16)
project(ocpbench_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): CXX=clang++")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(OCPBENCH_FLAGS_TEXT "fuzz")
set(PROJECT_SOURCE_DIR ${ROOT})
configure_file(${ROOT}/bench/cli/build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.h @ONLY)
set(FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
add_library(fuzz_cli STATIC ${ROOT}/bench/cli/benchmark_plan.cpp ${ROOT}/bench/cli/results_csv.cpp
            ${ROOT}/bench/cli/atomic_file.cpp ${ROOT}/src/solve_report.cpp)
target_include_directories(fuzz_cli PUBLIC ${ROOT}/include ${ROOT}/bench/cli ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fuzz_cli PUBLIC Eigen3::Eigen)
target_compile_options(fuzz_cli PUBLIC -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1)
foreach(target plan_fuzzer setting_fuzzer csv_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE fuzz_cli)
  target_compile_options(${target} PRIVATE ${FLAGS})
  target_link_options(${target} PRIVATE ${FLAGS})
endforeach()

# libFuzzer targets for quadlab's readers. A separate CMake project so that the normal build
# (g++) never needs clang:
#   cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build/fuzz
# or simply `make fuzz FUZZ_SECONDS=60` (fuzz/run.sh). Each target compiles only the sources it
# needs, with -fsanitize=fuzzer-no-link,address,undefined; every UB report aborts.
cmake_minimum_required(VERSION 3.25)
project(quadlab_fuzz LANGUAGES CXX)

option(QUADLAB_FUZZ "Build the libFuzzer targets (needs clang)" ON)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzzers need clang (configure with -DCMAKE_CXX_COMPILER=clang++-14)")
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)

set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# -O1 with line tables: fast to build on the shared machine, readable sanitizer stacks.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1")

# The library code under test.
add_library(quadlab_fuzz_lib STATIC
  ${ROOT}/src/io/table.cc
  ${ROOT}/src/io/json.cc
  ${ROOT}/src/core/types.cc
  ${ROOT}/src/lti/state_space.cc)
target_include_directories(quadlab_fuzz_lib PUBLIC ${ROOT}/include)
target_link_libraries(quadlab_fuzz_lib PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(quadlab_fuzz_lib PUBLIC ${SAN} -fsanitize=fuzzer-no-link)
target_link_options(quadlab_fuzz_lib PUBLIC ${SAN})

foreach(name table json)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE quadlab_fuzz_lib)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# The study loader: the loaders, the registry and what they use (models, references, tables).
# The runners, which the registry's table names but check_study never calls, are replaced by
# aborting definitions (study_runners_abort.cc), so that design, simulation and report code need
# not be compiled with clang here.
add_library(quadlab_fuzz_study_lib STATIC
  ${ROOT}/src/core/types.cc
  ${ROOT}/src/io/config.cc
  ${ROOT}/src/io/json.cc
  ${ROOT}/src/io/output.cc
  ${ROOT}/src/io/table.cc
  ${ROOT}/src/lti/state_space.cc
  ${ROOT}/src/models/mixer.cc
  ${ROOT}/src/models/quadrotor_6dof.cc
  ${ROOT}/src/models/rig_1dof.cc
  ${ROOT}/src/sim/references.cc
  ${ROOT}/src/sim/rig_sampled_loop.cc
  ${ROOT}/src/studies/registry.cc
  ${ROOT}/src/studies/rig_1dof_config.cc
  ${ROOT}/src/studies/hover_6dof_config.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/study_runners_abort.cc)
target_include_directories(quadlab_fuzz_study_lib PUBLIC ${ROOT}/include ${ROOT}/embedded)
target_compile_definitions(quadlab_fuzz_study_lib PUBLIC QUADLAB_VERSION="fuzz")
target_link_libraries(quadlab_fuzz_study_lib PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt yaml-cpp)
target_compile_options(quadlab_fuzz_study_lib PUBLIC ${SAN} -fsanitize=fuzzer-no-link)
target_link_options(quadlab_fuzz_study_lib PUBLIC ${SAN})

add_executable(fuzz_study ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_study.cc)
target_link_libraries(fuzz_study PRIVATE quadlab_fuzz_study_lib)
target_compile_definitions(fuzz_study PRIVATE QUADLAB_FUZZ_SOURCE_DIR="${ROOT}")
target_compile_options(fuzz_study PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_study PRIVATE -fsanitize=fuzzer)

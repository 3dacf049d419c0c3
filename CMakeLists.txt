cmake_minimum_required(VERSION 3.25)
project(quadlab VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Quadrotor identification, control design, simulation and firmware toolkit")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(QUADLAB_BUILD_TESTS "Build the unit and CLI tests" ON)
option(QUADLAB_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(QUADLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
if(QUADLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- the library: every src/**/*.cc that is not a test -------------------------------------
file(GLOB_RECURSE QUADLAB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cc)
list(FILTER QUADLAB_SOURCES EXCLUDE REGEX ".*_test\\.cc$")
add_library(quadlab STATIC ${QUADLAB_SOURCES})
add_library(quadlab::quadlab ALIAS quadlab)
target_include_directories(quadlab PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/embedded>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(quadlab PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp fmt::fmt)
target_compile_definitions(quadlab PUBLIC QUADLAB_VERSION="${PROJECT_VERSION}")

# --- the command-line tool: every apps/quadlab/*.cc (commands register themselves) ----------
file(GLOB QUADLAB_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/quadlab/*.cc)
add_executable(quadlab_cli ${QUADLAB_APP_SOURCES})
set_target_properties(quadlab_cli PROPERTIES OUTPUT_NAME quadlab RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(quadlab_cli PRIVATE quadlab CLI11::CLI11 fmt::fmt yaml-cpp)

if(QUADLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(QUADLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()

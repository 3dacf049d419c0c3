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
# Position-independent so that the Python extension (python/) links this same archive instead of
# compiling every source a second time; -fno-semantic-interposition lets the compiler inline and
# call directly as it does for non-PIC code (Debian's executables are PIE anyway).
set_target_properties(quadlab PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(quadlab PRIVATE -fno-semantic-interposition)
target_include_directories(quadlab PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/embedded>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(quadlab PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp fmt::fmt)
target_compile_definitions(quadlab PUBLIC QUADLAB_VERSION="${PROJECT_VERSION}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in ${PROJECT_BINARY_DIR}/generated/quadlab/version.h @ONLY)
target_include_directories(quadlab PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
# `git describe` at every build into generated/quadlab/git_version.h (rewritten only when it
# changes), recorded in each study's results.json provenance (src/studies/registry.cc).
add_custom_target(quadlab_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${PROJECT_BINARY_DIR}/generated/quadlab/git_version.h
          -P ${PROJECT_SOURCE_DIR}/cmake/git_describe.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/quadlab/git_version.h VERBATIM)
add_dependencies(quadlab quadlab_git_version)

# --- the command-line tool: every apps/quadlab/*.cc (commands register themselves) ----------
file(GLOB QUADLAB_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/quadlab/*.cc)
add_executable(quadlab_cli ${QUADLAB_APP_SOURCES})
set_target_properties(quadlab_cli PROPERTIES OUTPUT_NAME quadlab RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(quadlab_cli PRIVATE quadlab CLI11::CLI11 fmt::fmt yaml-cpp)

# --- installation: headers, library, CLI, CMake package config and pkg-config file ----------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS quadlab EXPORT quadlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS quadlab_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/quadlab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/quadlab/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quadlab)
if(EXISTS ${PROJECT_SOURCE_DIR}/embedded)
  install(DIRECTORY embedded/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(EXPORT quadlabTargets NAMESPACE quadlab:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadlab)
configure_package_config_file(cmake/quadlabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/quadlabConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadlab)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quadlabConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quadlabConfig.cmake ${PROJECT_BINARY_DIR}/quadlabConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadlab)
configure_file(cmake/quadlab.pc.in ${PROJECT_BINARY_DIR}/quadlab.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/quadlab.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(QUADLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(QUADLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Firmware generator, AVR build tests and the processor-in-the-loop harness (issue 7).
include(firmware/firmware.cmake)

# Python bindings (issue 10, python/): built when pybind11 is found (scripts/install-deps.sh
# installs pybind11-dev); not with the sanitizer preset (the module would need libasan preloaded).
set(QUADLAB_PYTHON /usr/bin/python3 CACHE FILEPATH "Python for the bindings and their tests (Debian's, with numpy)")
if(NOT QUADLAB_SANITIZE AND EXISTS ${PROJECT_SOURCE_DIR}/python/CMakeLists.txt)
  set(PYTHON_EXECUTABLE ${QUADLAB_PYTHON})
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "quadlab: pybind11 not found; the Python bindings are not built (scripts/install-deps.sh)")
  endif()
endif()
# C++ examples (issue 10, examples/cpp/): built with the project, each run and checked by ctest.
if(EXISTS ${PROJECT_SOURCE_DIR}/examples/cpp/CMakeLists.txt)
  add_subdirectory(examples/cpp)
endif()

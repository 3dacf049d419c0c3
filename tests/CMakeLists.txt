find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per library folder (src/<module>/*_test.cc), so that a change in one
# module relinks only its own tests.
file(GLOB QUADLAB_MODULE_DIRS LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/src/*)
foreach(dir ${QUADLAB_MODULE_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(module ${dir} NAME)
    file(GLOB_RECURSE module_tests CONFIGURE_DEPENDS ${dir}/*_test.cc)
    if(module_tests)
      add_executable(quadlab_${module}_tests ${module_tests})
      target_link_libraries(quadlab_${module}_tests PRIVATE quadlab GTest::gtest_main GTest::gmock yaml-cpp fmt::fmt)
      target_include_directories(quadlab_${module}_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
      target_compile_definitions(quadlab_${module}_tests PRIVATE
        QUADLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      gtest_discover_tests(quadlab_${module}_tests DISCOVERY_TIMEOUT 60
                           PROPERTIES LABELS ${module})
    endif()
  endif()
endforeach()

# Command-line tests: run the real binary and check exit code, stdout JSON and stderr.
file(GLOB QUADLAB_CLI_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/cli/*.cc)
if(QUADLAB_CLI_TESTS)
  add_executable(quadlab_cli_tests ${QUADLAB_CLI_TESTS})
  target_link_libraries(quadlab_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json fmt::fmt)
  target_include_directories(quadlab_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(quadlab_cli_tests PRIVATE
    QUADLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QUADLAB_BINARY="$<TARGET_FILE:quadlab_cli>")
  add_dependencies(quadlab_cli_tests quadlab_cli)
  gtest_discover_tests(quadlab_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endif()

# Install the library and build a downstream project against it (find_package + pkg-config).
add_test(NAME install.downstream_find_package
         COMMAND ${PROJECT_SOURCE_DIR}/tests/install/downstream_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.downstream_find_package PROPERTIES LABELS install TIMEOUT 300)

# Report: sample report, index and the headless-Chromium check (tests/report/CMakeLists.txt).
add_subdirectory(report)

# API reference: Doxygen warnings fail the test (tests/docs/CMakeLists.txt).
add_subdirectory(docs)

# API-reference check (issue 10, "docs build without warnings"): runs docs/doxygen_check.sh, the
# script behind `make docs`, into this build directory, so that an undocumented public member or
# a bad Doxygen command fails `make test`. About 1 s of CPU (Doxygen over include/ and docs/,
# HTML only); 14 s of wall time on the loaded shared machine, hence the generous timeout.
#
# QUADLAB_DOCS_CHECK_ONLY may list paths (relative to the source root) whose warnings alone fail
# the test (docs/doxygen_check.sh --only); empty, as now that `make docs` is clean, every header
# and page counts.
set(QUADLAB_DOCS_CHECK_ONLY "")

find_program(QUADLAB_DOXYGEN doxygen)
if(QUADLAB_DOCS_CHECK_ONLY)
  set(only_args --only ${QUADLAB_DOCS_CHECK_ONLY})
else()
  set(only_args)
endif()
if(QUADLAB_DOXYGEN)
  add_test(NAME docs.doxygen_warnings
           COMMAND bash ${PROJECT_SOURCE_DIR}/docs/doxygen_check.sh ${CMAKE_CURRENT_BINARY_DIR}/api
                   ${only_args})
  set_tests_properties(docs.doxygen_warnings PROPERTIES LABELS docs TIMEOUT 120
                       ENVIRONMENT "DOXYGEN=${QUADLAB_DOXYGEN}")
else()
  # Visible as "skipped" rather than silently absent (scripts/install-deps.sh installs doxygen).
  message(STATUS "quadlab: doxygen not found; the docs test is skipped")
  add_test(NAME docs.doxygen_warnings
           COMMAND ${CMAKE_COMMAND} -E echo "doxygen not installed (scripts/install-deps.sh)")
  set_tests_properties(docs.doxygen_warnings PROPERTIES LABELS docs SKIP_REGULAR_EXPRESSION
                       "doxygen not installed")
endif()

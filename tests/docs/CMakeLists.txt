# API-reference check (issue 10, "docs build without warnings"): runs docs/doxygen_check.sh, the
# script behind `make docs`, into this build directory, so that an undocumented public member or
# a bad Doxygen command fails `make test`. About 1 s of CPU (Doxygen over include/ and docs/,
# HTML only); 14 s of wall time on the loaded shared machine, hence the generous timeout.
#
# QUADLAB_DOCS_CHECK_ONLY lists the paths (relative to the source root) whose warnings fail the
# test; warnings elsewhere are printed but do not fail it. Headers still being documented by
# other work are left out for now. Once `make docs` is clean, set it to empty so that every
# header counts:
#   set(QUADLAB_DOCS_CHECK_ONLY "")
set(QUADLAB_DOCS_CHECK_ONLY
    include/quadlab/core include/quadlab/io include/quadlab/lti include/quadlab/report
    include/quadlab/ident include/quadlab/models docs/namespaces.dox)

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

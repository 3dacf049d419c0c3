# Report tests that need more than gtest: a sample report generated from synthetic data by
# quadlab_report_sample, its index written by the real CLI (`quadlab report index`), and both
# rendered in headless Chromium by browser_check.mjs (skipped only if Chromium is not installed).
add_executable(quadlab_report_sample make_sample_report.cc)
target_link_libraries(quadlab_report_sample PRIVATE quadlab fmt::fmt)

set(QUADLAB_REPORT_SAMPLE_DIR ${CMAKE_CURRENT_BINARY_DIR}/sample_out)
add_test(NAME report.sample.generate
         COMMAND ${CMAKE_COMMAND} -E env --unset=QUADLAB_GNUPLOT
                 $<TARGET_FILE:quadlab_report_sample> ${QUADLAB_REPORT_SAMPLE_DIR})
set_tests_properties(report.sample.generate PROPERTIES
  FIXTURES_SETUP report_sample LABELS report TIMEOUT 120)

add_test(NAME report.sample.index
         COMMAND $<TARGET_FILE:quadlab_cli> report index --out ${QUADLAB_REPORT_SAMPLE_DIR})
set_tests_properties(report.sample.index PROPERTIES
  FIXTURES_REQUIRED report_sample FIXTURES_SETUP report_index LABELS report
  PASS_REGULAR_EXPRESSION "\"count\":1")

find_program(QUADLAB_BASH bash REQUIRED)
# The sample report and the index, in one browser session.
add_test(NAME report.browser.sample
         COMMAND ${QUADLAB_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh
                 --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots --min-figures 7
                 ${QUADLAB_REPORT_SAMPLE_DIR}/sample/report.html)
set_tests_properties(report.browser.sample PROPERTIES
  FIXTURES_REQUIRED "report_sample;report_index" SKIP_RETURN_CODE 77 LABELS "report;browser" TIMEOUT 240)

add_test(NAME report.browser.index
         COMMAND ${QUADLAB_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh
                 --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots
                 ${QUADLAB_REPORT_SAMPLE_DIR}/index.html)
set_tests_properties(report.browser.index PROPERTIES
  FIXTURES_REQUIRED "report_index" SKIP_RETURN_CODE 77 LABELS "report;browser" TIMEOUT 240)

# The checker itself must catch each kind of broken page (each page has one defect), in one
# browser session: it exits 0 only if every page failed with the expected message.
set(bad ${CMAKE_CURRENT_SOURCE_DIR}/bad_pages)
add_test(NAME report.browser.detects_broken_pages
         COMMAND ${QUADLAB_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh --expect-failures
                 "${bad}/blank.html=blank page"
                 "${bad}/console_error.html=console error: deliberate error"
                 "${bad}/missing_image.html=image did not load"
                 "${bad}/too_wide.html=element wider than the page"
                 "${bad}/empty_figure.html=draws nothing")
set_tests_properties(report.browser.detects_broken_pages PROPERTIES
  SKIP_RETURN_CODE 77 LABELS "report;browser" TIMEOUT 240)

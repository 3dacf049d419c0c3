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

# The bundled hover-6dof study's own report (issue 6): a short run of examples/hover-6dof/study.yaml
# (same vehicle, loops and figures; shorter horizons) generated into the build directory, an index
# linking it, and both rendered in headless Chromium. The short study is written at configure time
# from the bundled file, so it follows every change to it.
set(QUADLAB_HOVER_STUDY ${PROJECT_SOURCE_DIR}/examples/hover-6dof/study.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${QUADLAB_HOVER_STUDY})
file(READ ${QUADLAB_HOVER_STUDY} hover_yaml)
foreach(edit IN ITEMS "step_duration_s: 10|step_duration_s: 6" "ramp_duration_s: 20|ramp_duration_s: 13"
                      "sine_periods: 20|sine_periods: 7" "circle_duration_s: 120|circle_duration_s: 20"
                      "helix_duration_s: 120|helix_duration_s: 20" "complex_helix_duration_s: 250|complex_helix_duration_s: 40"
                      "angles_deg: [1, 5, 10, 20, 30, 45, 60]|angles_deg: [1, 10, 30, 60]"
                      "positions_m: [0.1, 0.5, 1, 2, 5, 10]|positions_m: [0.1, 1, 10]")
  string(REPLACE "|" ";" pair "${edit}")
  list(GET pair 0 from)
  list(GET pair 1 to)
  string(FIND "${hover_yaml}" "${from}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "tests/report: '${from}' not found in ${QUADLAB_HOVER_STUDY}")
  endif()
  string(REPLACE "${from}" "${to}" hover_yaml "${hover_yaml}")
endforeach()
set(QUADLAB_HOVER_REPORT_DIR ${CMAKE_CURRENT_BINARY_DIR}/hover_out)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/hover-6dof-short.yaml "${hover_yaml}")

add_test(NAME report.hover.generate
         COMMAND $<TARGET_FILE:quadlab_cli> run ${CMAKE_CURRENT_BINARY_DIR}/hover-6dof-short.yaml
                 --out ${QUADLAB_HOVER_REPORT_DIR}/hover-6dof)
set_tests_properties(report.hover.generate PROPERTIES
  FIXTURES_SETUP report_hover LABELS report TIMEOUT 120)
add_test(NAME report.hover.index
         COMMAND $<TARGET_FILE:quadlab_cli> report index --out ${QUADLAB_HOVER_REPORT_DIR})
set_tests_properties(report.hover.index PROPERTIES
  FIXTURES_REQUIRED report_hover FIXTURES_SETUP report_hover_index LABELS report
  PASS_REGULAR_EXPRESSION "\"count\":1")
# 10 figures: steps, pole maps, 3 trajectories, ramp, sine, cascade poles, cascade steps, validity.
add_test(NAME report.browser.hover
         COMMAND ${QUADLAB_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh
                 --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots --min-figures 10
                 ${QUADLAB_HOVER_REPORT_DIR}/hover-6dof/report.html)
set_tests_properties(report.browser.hover PROPERTIES
  FIXTURES_REQUIRED "report_hover" SKIP_RETURN_CODE 77 LABELS "report;browser" TIMEOUT 240)
add_test(NAME report.browser.hover_index
         COMMAND ${QUADLAB_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh
                 --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots ${QUADLAB_HOVER_REPORT_DIR}/index.html)
set_tests_properties(report.browser.hover_index PROPERTIES
  FIXTURES_REQUIRED "report_hover_index" SKIP_RETURN_CODE 77 LABELS "report;browser" TIMEOUT 240)

# The bundled rig-1dof study's report (issue 6): the study as shipped (a few seconds), its 14
# figures and report.html rendered in headless Chromium.
set(QUADLAB_RIG_REPORT_DIR ${CMAKE_CURRENT_BINARY_DIR}/rig_out)
add_test(NAME report.rig.generate
         COMMAND $<TARGET_FILE:quadlab_cli> run ${PROJECT_SOURCE_DIR}/examples/rig-1dof/study.yaml
                 --out ${QUADLAB_RIG_REPORT_DIR}/rig-1dof)
set_tests_properties(report.rig.generate PROPERTIES
  FIXTURES_SETUP report_rig LABELS report TIMEOUT 180)
# 14 figures: thesis 12-19 (with the log comparison), pole-zero maps, published vs physical gains,
# controllers compared, 25-degree step and impulse on the simulated rig.
add_test(NAME report.browser.rig
         COMMAND ${QUADLAB_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh
                 --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots --min-figures 14
                 ${QUADLAB_RIG_REPORT_DIR}/rig-1dof/report.html)
set_tests_properties(report.browser.rig PROPERTIES
  FIXTURES_REQUIRED "report_rig" SKIP_RETURN_CODE 77 LABELS "report;browser" TIMEOUT 240)

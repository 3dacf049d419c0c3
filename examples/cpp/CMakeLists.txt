# C++ examples (issue 10): each a short program against the public headers, linked to
# quadlab::quadlab as a downstream project would, and run by ctest with its output checked
# numerically by check_example.py (independent reference values: closed forms, numpy, SPEC.md).
set(QUADLAB_EXAMPLES rig_controller hover_altitude_lqi helix_nonlinear thrust_fit two_dof_rig)
foreach(ex ${QUADLAB_EXAMPLES})
  add_executable(example_${ex} ${ex}.cc)
  set_target_properties(example_${ex} PROPERTIES OUTPUT_NAME ${ex})
  target_link_libraries(example_${ex} PRIVATE quadlab::quadlab fmt::fmt)
  if(QUADLAB_BUILD_TESTS)
    add_test(NAME examples.${ex}
             COMMAND ${QUADLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_example.py ${ex}
                     $<TARGET_FILE:example_${ex}> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(examples.${ex} PROPERTIES LABELS examples TIMEOUT 300)
  endif()
endforeach()

# ctest python.install_import: installs the `python` component into a scratch prefix and imports
# quadlab from there, from a directory outside the build and source trees.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} --component python
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install --component python failed (${rc})")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${SITE}
          ${PYTHON} -c "import quadlab, os; f = quadlab.__file__; assert f.startswith(os.environ['PYTHONPATH']), f; p = quadlab.poles(quadlab.StateSpace([[0, 1], [-2, -3]], [[0], [1]], [[1, 0]], [[0]])); assert abs(p[0] + 2) < 1e-12 and abs(p[1] + 1) < 1e-12, p; print('installed quadlab', quadlab.__version__, 'at', f, 'poles', p)"
  WORKING_DIRECTORY ${PREFIX}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import quadlab from the installed tree failed")
endif()

# Python bindings (issue 10): the extension module quadlab._quadlab (python/quadlab_py.cc) and the
# package python/quadlab/ around it.
#
#  * Build tree: <build>/python/quadlab/{__init__.py, _quadlab.<EXT_SUFFIX>}; with
#    PYTHONPATH=<build>/python, `/usr/bin/python3 -c "import quadlab"` works.
#  * Install: into the site-packages directory of QUADLAB_PYTHON (Debian's /usr/bin/python3)
#    relative to CMAKE_INSTALL_PREFIX (lib/python3.X/dist-packages, on Debian's sys.path for the
#    default prefix /usr/local), computed below at configure time.
#
# The library proper is built position-independent (top-level CMakeLists.txt), so the extension
# links that same archive: no second compilation of the sources.

set(QUADLAB_PY_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/quadlab)
pybind11_add_module(quadlab_python MODULE quadlab_py.cc)
set_target_properties(quadlab_python PROPERTIES OUTPUT_NAME _quadlab
                      LIBRARY_OUTPUT_DIRECTORY ${QUADLAB_PY_PACKAGE_DIR})
target_link_libraries(quadlab_python PRIVATE quadlab)
target_compile_options(quadlab_python PRIVATE -fno-semantic-interposition)

# Pure-Python part of the package, copied next to the extension at build time.
file(GLOB QUADLAB_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/quadlab/*.py)
foreach(f ${QUADLAB_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(TARGET quadlab_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${QUADLAB_PY_PACKAGE_DIR}/${name})
endforeach()

# site-packages of QUADLAB_PYTHON relative to its installation base (Debian: posix_local scheme,
# base /usr/local → lib/python3.11/dist-packages).
execute_process(
  COMMAND ${QUADLAB_PYTHON} -c
    "import os, sysconfig; s = sysconfig.get_default_scheme(); p = sysconfig.get_path('platlib', s, vars={'base': '/B', 'platbase': '/B'}); print(os.path.relpath(p, '/B/local' if s == 'posix_local' else '/B'))"
  OUTPUT_VARIABLE QUADLAB_PY_SITE_REL OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR QUADLAB_PY_SITE_REL STREQUAL "")
  message(FATAL_ERROR "quadlab: cannot ask ${QUADLAB_PYTHON} for its site-packages path")
endif()
set(QUADLAB_PYTHON_INSTALL_DIR ${QUADLAB_PY_SITE_REL} CACHE STRING
    "Where `quadlab` is installed, relative to CMAKE_INSTALL_PREFIX (from ${QUADLAB_PYTHON})")
install(TARGETS quadlab_python LIBRARY DESTINATION ${QUADLAB_PYTHON_INSTALL_DIR}/quadlab
        COMPONENT python)
install(FILES ${QUADLAB_PY_FILES} DESTINATION ${QUADLAB_PYTHON_INSTALL_DIR}/quadlab COMPONENT python)
message(STATUS "quadlab: Python bindings for ${QUADLAB_PYTHON}, installed to <prefix>/${QUADLAB_PYTHON_INSTALL_DIR}")

# Tests: the unittest suite python/tests/ on the build tree, and an install of the python
# component into a scratch prefix imported from there.
if(QUADLAB_BUILD_TESTS)
  add_test(NAME python.unittest
           COMMAND ${QUADLAB_PYTHON} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -t ${CMAKE_CURRENT_SOURCE_DIR}/tests -v)
  set_tests_properties(python.unittest PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};QUADLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};QUADLAB_CLI=$<TARGET_FILE:quadlab_cli>")
  add_test(NAME python.install_import
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test
                   -DSITE=${QUADLAB_PYTHON_INSTALL_DIR} -DPYTHON=${QUADLAB_PYTHON}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(python.install_import PROPERTIES LABELS python TIMEOUT 120)
endif()

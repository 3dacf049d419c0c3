# Writes OUT (generated/quadlab/git_version.h) with `git describe --tags --always` of SOURCE_DIR
# plus "-dirty" when tracked files differ from HEAD (git diff-index, which, unlike
# `describe --dirty`, never takes the index lock that engineers committing meanwhile need), run at every build by the quadlab_git_version target (CMakeLists.txt). The file is
# rewritten only when the description changes, so that an unchanged tree rebuilds nothing.
# Outside a git checkout (a release tarball) the description is empty and results.json records
# the release version only.
#   cmake -DSOURCE_DIR=... -DOUT=... -P cmake/git_describe.cmake
set(describe "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env GIT_OPTIONAL_LOCKS=0
                          "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --tags --always
                  OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    set(describe "")
  else()
    execute_process(COMMAND ${CMAKE_COMMAND} -E env GIT_OPTIONAL_LOCKS=0
                            "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" diff-index --quiet HEAD --
                    OUTPUT_QUIET ERROR_QUIET RESULT_VARIABLE dirty)
    if(NOT dirty EQUAL 0)
      string(APPEND describe "-dirty")
    endif()
  endif()
endif()
string(REPLACE "\\" "\\\\" describe "${describe}")
string(REPLACE "\"" "\\\"" describe "${describe}")
set(content "// Generated at build time by cmake/git_describe.cmake: do not edit.\n#pragma once\n#define QUADLAB_GIT_DESCRIBE \"${describe}\"\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL content)
  file(WRITE "${OUT}" "${content}")
endif()

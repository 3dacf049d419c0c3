# Firmware for the 1-DOF rig (issue 7): included from the top-level CMakeLists.txt.
#  1. The sketch templates and embedded headers are compiled into the library (the generator
#     writes complete sketches without needing the source tree).
#  2. If simavr is installed (scripts/install-deps.sh installs it), the processor-in-the-loop
#     harness pil/ is built and linked into the CLI (`quadlab pil`).
#  3. Tests: host tests of the embedded law are in src/embedded_host (tests/CMakeLists.txt); if
#     avr-g++ and the Arduino core are present, ctest also builds the generated firmware and
#     runs a short PIL scenario on it.

# --- 1. templates ---------------------------------------------------------------------------
file(GLOB QUADLAB_FW_TEMPLATE_INPUTS CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/firmware/sketch/*
     ${PROJECT_SOURCE_DIR}/embedded/quadlab_embedded/*.h)
set(QUADLAB_FW_TEMPLATES_CC ${PROJECT_BINARY_DIR}/generated/firmware_templates.cc)
add_custom_command(
  OUTPUT ${QUADLAB_FW_TEMPLATES_CC}
  COMMAND ${CMAKE_COMMAND} -DOUT=${QUADLAB_FW_TEMPLATES_CC}
          -DSKETCH_DIR=${PROJECT_SOURCE_DIR}/firmware/sketch
          -DEMBEDDED_DIR=${PROJECT_SOURCE_DIR}/embedded/quadlab_embedded
          -DTEMPLATES_H=${PROJECT_SOURCE_DIR}/src/firmware/templates.h
          -P ${PROJECT_SOURCE_DIR}/firmware/embed_templates.cmake
  DEPENDS ${QUADLAB_FW_TEMPLATE_INPUTS} ${PROJECT_SOURCE_DIR}/firmware/embed_templates.cmake
  COMMENT "Embedding the firmware sketch templates")
target_sources(quadlab PRIVATE ${QUADLAB_FW_TEMPLATES_CC})

# --- 2. processor-in-the-loop on simavr ---------------------------------------------------------
find_path(SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr)
find_library(SIMAVR_LIBRARY simavr)
if(SIMAVR_INCLUDE_DIR AND SIMAVR_LIBRARY)
  message(STATUS "quadlab: simavr found (${SIMAVR_LIBRARY}); building the PIL harness")
  file(GLOB QUADLAB_PIL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/pil/*.cc)
  list(FILTER QUADLAB_PIL_SOURCES EXCLUDE REGEX ".*_test\\.cc$")
  add_library(quadlab_pil STATIC ${QUADLAB_PIL_SOURCES})
  target_include_directories(quadlab_pil PUBLIC ${PROJECT_SOURCE_DIR}/pil)
  target_include_directories(quadlab_pil SYSTEM PRIVATE ${SIMAVR_INCLUDE_DIR})
  target_link_libraries(quadlab_pil PUBLIC quadlab PRIVATE ${SIMAVR_LIBRARY} fmt::fmt)
  target_link_libraries(quadlab_cli PRIVATE quadlab_pil)
  target_compile_definitions(quadlab_cli PRIVATE QUADLAB_HAVE_PIL=1)
else()
  message(STATUS "quadlab: simavr not found; `quadlab pil` is not built (scripts/install-deps.sh)")
endif()

# --- 3. firmware build + PIL tests --------------------------------------------------------------
find_program(QUADLAB_AVR_GXX avr-g++)
if(QUADLAB_BUILD_TESTS AND TARGET quadlab_pil AND QUADLAB_AVR_GXX
   AND EXISTS /usr/share/arduino/hardware/arduino/avr/cores/arduino/Arduino.h)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(QUADLAB_FW_TEST_DIR ${PROJECT_BINARY_DIR}/firmware_test)
  # Fixture: generate the sketch for the test design and build it for the ATmega328P.
  add_test(NAME firmware_build
           COMMAND ${CMAKE_COMMAND} -E env bash ${PROJECT_SOURCE_DIR}/firmware/make-firmware.sh
                   $<TARGET_FILE:quadlab_cli> ${PROJECT_SOURCE_DIR}/firmware/test/short_design.yaml
                   ${QUADLAB_FW_TEST_DIR})
  set_tests_properties(firmware_build PROPERTIES FIXTURES_SETUP quadlab_firmware LABELS firmware)
  file(GLOB QUADLAB_PIL_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/pil/*_test.cc)
  if(QUADLAB_PIL_TESTS)
    add_executable(quadlab_pil_tests ${QUADLAB_PIL_TESTS})
    target_link_libraries(quadlab_pil_tests PRIVATE quadlab_pil GTest::gtest_main fmt::fmt yaml-cpp)
    target_compile_definitions(quadlab_pil_tests PRIVATE
      QUADLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      QUADLAB_FIRMWARE_TEST_DIR="${QUADLAB_FW_TEST_DIR}"
      QUADLAB_BINARY="$<TARGET_FILE:quadlab_cli>")
    add_dependencies(quadlab_pil_tests quadlab_cli)
    gtest_discover_tests(quadlab_pil_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES FIXTURES_REQUIRED quadlab_firmware LABELS firmware)
  endif()
  # The CLI's PIL good run (tests/cli/firmware_cli_test.cc) needs the fixture's ELF: run it here
  # with the ELF in the environment (its copy in the plain cli run skips).
  if(TARGET quadlab_cli_tests)
    add_test(NAME firmware_cli_pil
             COMMAND ${CMAKE_COMMAND} -E env QUADLAB_PIL_ELF=${QUADLAB_FW_TEST_DIR}/build/quadlab_rig.elf
                     $<TARGET_FILE:quadlab_cli_tests> --gtest_filter=CliPil.*)
    set_tests_properties(firmware_cli_pil PROPERTIES FIXTURES_REQUIRED quadlab_firmware
                         LABELS "firmware;cli")
  endif()
endif()

# The probe of one vehicle's folded library (tests/folded_probe.py writes it), linked as an embedded
# user would: FLAPSYM_VEHICLE=<vehicle> and flapsym::vehicle. Built for the host (optionally with
# sanitizers) and, with flapsym/simulator/firmware/cortex-m4.cmake, for QEMU's mps2-an386.
cmake_minimum_required(VERSION 3.13)
project(flapsym_probe_folded C)

set(FLAPSYM_DIR "" CACHE PATH "the generated/c directory")
set(PROBE_SOURCE "" CACHE FILEPATH "the probe program")
add_subdirectory(${FLAPSYM_DIR} flapsym)

add_executable(probe ${PROBE_SOURCE})
target_link_libraries(probe PRIVATE flapsym::vehicle)
set_target_properties(probe PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
    set(FIRMWARE ${CMAKE_CURRENT_SOURCE_DIR}/../../../flapsym/simulator/firmware)
    target_sources(probe PRIVATE ${FIRMWARE}/startup.c)
    set_source_files_properties(${FIRMWARE}/startup.c PROPERTIES COMPILE_OPTIONS "-Wno-pedantic")
    target_link_options(probe PRIVATE --specs=rdimon.specs -T${FIRMWARE}/mps2_an386.ld -Wl,--gc-sections)
    set_target_properties(probe PROPERTIES SUFFIX ".elf")
endif()

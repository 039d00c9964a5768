# The probe program: every flapsym_doman2009 function at the points of probe_points.h. Built for the
# host (optionally with sanitizers) and, with flapsym/simulator/firmware/cortex-m4.cmake, for QEMU's mps2-an386
# with that folder's start-up and linker script (the processor-in-the-loop firmware's).
cmake_minimum_required(VERSION 3.13)
project(flapsym_probe C)

set(FLAPSYM_DIR "" CACHE PATH "the generated/c directory")
set(PROBE_POINTS_DIR "" CACHE PATH "directory holding probe_points.h")
add_subdirectory(${FLAPSYM_DIR} flapsym)

add_executable(probe probe.c probe_schenato2003.c)
target_include_directories(probe PRIVATE ${PROBE_POINTS_DIR})
target_link_libraries(probe PRIVATE flapsym)
set_target_properties(probe PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
    set(FIRMWARE ${CMAKE_CURRENT_SOURCE_DIR}/../../flapsym/simulator/firmware)
    target_sources(probe PRIVATE ${FIRMWARE}/startup.c)
    set_source_files_properties(${FIRMWARE}/startup.c PROPERTIES COMPILE_OPTIONS "-Wno-pedantic")
    target_link_options(probe PRIVATE --specs=rdimon.specs -T${FIRMWARE}/mps2_an386.ld -Wl,--gc-sections)
    set_target_properties(probe PROPERTIES SUFFIX ".elf")
endif()

# The processor-in-the-loop firmware for QEMU's mps2-an386 (Cortex-M4F, float), built with this folder's
# cortex-m4.cmake: processor_in_loop.c's request loop, a command table (commands_hover.c, the vehicle's
# hover controller, or PIL_COMMANDS), linked with that vehicle's folded library flapsym_<vehicle> of generated/c.
#   cmake -S . -B build -DCMAKE_TOOLCHAIN_FILE=$PWD/cortex-m4.cmake -DFLAPSYM_DIR=.../generated/c -DPIL_VEHICLE=robofly
cmake_minimum_required(VERSION 3.13)
project(flapsym_processor_in_loop C)

if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "build type" FORCE)  # -Os, as on the flight controller
endif()
set(FLAPSYM_DIR "" CACHE PATH "the generated/c directory")
set(PIL_VEHICLE "robofly" CACHE STRING "the vehicle whose folded library is linked")
set(PIL_COMMANDS "${CMAKE_CURRENT_SOURCE_DIR}/commands_hover.c" CACHE FILEPATH "the command table")

# every function its own section (the link keeps only what is called, nm sizes each function), and each
# unit's stack frames and call graph (.su, .ci beside the objects) for the worst-case stack of a call
add_compile_options(-ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su)

set(FLAPSYM_SINGLE_PRECISION ON CACHE BOOL "flapsym_real is float" FORCE)  # the protocol carries floats
add_subdirectory(${FLAPSYM_DIR} flapsym)

add_executable(processor_in_loop processor_in_loop.c ${PIL_COMMANDS} startup.c)
target_include_directories(processor_in_loop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# the vehicle the command table serves (commands_hover.c: its hover controller)
target_compile_definitions(processor_in_loop PRIVATE "PIL_VEHICLE_NAME=\"${PIL_VEHICLE}\""
                           "PIL_HOVER_HEADER=\"flapsym/${PIL_VEHICLE}_hover.h\"" "PIL_HOVER_PREFIX=flapsym_${PIL_VEHICLE}_hover")
# the general library too, for a table calling it (the cortex_m4 backend's): from a static
# library the link takes only the objects some command calls
target_link_libraries(processor_in_loop PRIVATE flapsym_${PIL_VEHICLE} flapsym)
set_target_properties(processor_in_loop PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      SUFFIX ".elf")
target_compile_options(processor_in_loop PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion)
set_source_files_properties(startup.c PROPERTIES COMPILE_OPTIONS "-Wno-pedantic")
# semihosting newlib (rdimon) for stdin, stdout and exit; the map names where every byte went
target_link_options(processor_in_loop PRIVATE --specs=rdimon.specs -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
                    -Wl,--gc-sections -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/processor_in_loop.map)

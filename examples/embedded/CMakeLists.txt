# An embedded project consuming flapsym: add_subdirectory on generated/c, link the static library.
#   host:       cmake -S . -B build && cmake --build build && ./build/flapsym_example
#   Cortex-M4F: cmake -S . -B build-m4 -DCMAKE_TOOLCHAIN_FILE=$PWD/../../flapsym/simulator/firmware/cortex-m4.cmake \
#               && cmake --build build-m4
cmake_minimum_required(VERSION 3.13)
project(flapsym_example C)

# Built optimised unless told otherwise: for size on the flight controller (-Os, where the library checks
# its inputs from constant tables), for speed on the host.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    if(CMAKE_CROSSCOMPILING)
        set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "build type" FORCE)
    else()
        set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
    endif()
endif()

# float on the flight controller: float literals and sinf/cosf only (set before add_subdirectory)
set(FLAPSYM_SINGLE_PRECISION ON CACHE BOOL "flapsym_real is float")
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../generated/c flapsym)

add_executable(flapsym_example main.c)
target_link_libraries(flapsym_example PRIVATE flapsym)
set_target_properties(flapsym_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
    # bare metal: newlib with stub system calls; a real board links its own start-up and linker script
    target_link_options(flapsym_example PRIVATE --specs=nosys.specs -Wl,--gc-sections)
    set_target_properties(flapsym_example PROPERTIES SUFFIX ".elf")
endif()

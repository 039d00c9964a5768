# Test project: consumes generated/c through add_subdirectory, as a user would, and links the static
# library whole into a shared library for ctypes.
cmake_minimum_required(VERSION 3.24)
project(flapsym_tests C)

set(FLAPSYM_DIR "" CACHE PATH "the generated/c directory")
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_subdirectory(${FLAPSYM_DIR} flapsym)

add_library(flapsym_ctypes SHARED ctypes_entry.c)
target_link_libraries(flapsym_ctypes PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,flapsym>")
set_target_properties(flapsym_ctypes PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

# A project that takes flapsym as an installed package, as a firmware project would: find_package, then
# the general library and one vehicle's folded library (tests/codegen/backends/c/test_c_package.py).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where generated/c was installed>
cmake_minimum_required(VERSION 3.13)
project(flapsym_consumer C)

set(CONSUMER_VERSION "0.1" CACHE STRING "the flapsym version asked for")
set(CONSUMER_COMPONENTS "robofly" CACHE STRING "the vehicles asked for")
find_package(flapsym ${CONSUMER_VERSION} CONFIG REQUIRED COMPONENTS ${CONSUMER_COMPONENTS})

add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE flapsym::flapsym flapsym::flapsym_robofly)
set_target_properties(consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
# the precision the package's config states, beside the one its targets' compile definition gives the code
if(flapsym_SINGLE_PRECISION)
    target_compile_definitions(consumer PRIVATE CONSUMER_PACKAGE_SINGLE=1)
else()
    target_compile_definitions(consumer PRIVATE CONSUMER_PACKAGE_SINGLE=0)
endif()

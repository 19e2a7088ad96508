# versor as a CMake library target, for firmware projects (Zephyr, ESP-IDF,
# STM32CubeMX/CubeIDE CMake, plain arm-none-eabi) and hosts:
#
#   add_subdirectory(versor)                       # this directory
#   target_link_libraries(app PRIVATE versor)      # headers: #include "versor/versor.h"
#
# The compiler and CPU flags come from the including project (its toolchain
# file); versor adds only the flags its numerics rely on (README "Compiler
# flags"). cmake/README.md has the per-framework recipes; cmake/example/ is a
# bare-metal Cortex-M4F firmware built this way (make test-cmake).
cmake_minimum_required(VERSION 3.13)
project(versor VERSION 0.1.0 LANGUAGES C)

option(VERSOR_STRICT_WARNINGS "Build the library with the project's strict warnings and -Werror" OFF)
option(VERSOR_LINK_LIBM "Link the C maths library (sqrtf, sinf, atan2f, ...) into consumers" ON)

file(GLOB VERSOR_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.c")
add_library(versor STATIC ${VERSOR_SOURCES})
add_library(versor::versor ALIAS versor)

target_include_directories(versor PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
set_target_properties(versor PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

# No errno from sqrtf (else a compare and a cold call after every vsqrt), and
# FMA contraction (ISO C mode turns it off otherwise). Private: they change
# how the library is compiled, not how callers must compile.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(versor PRIVATE -fno-math-errno -ffp-contract=fast)
    if(VERSOR_STRICT_WARNINGS)
        target_compile_options(versor PRIVATE
            -Wall -Wextra -Wpedantic -Wdouble-promotion -Wconversion -Wfloat-conversion
            -Wfloat-equal -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Werror)
    endif()
endif()
if(VERSOR_LINK_LIBM)
    target_link_libraries(versor PUBLIC m)
endif()

# Install rules only when versor is the top-level project (not inside firmware).
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
    include(GNUInstallDirs)
    install(TARGETS versor ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(DIRECTORY include/versor DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()

# A bare-metal Cortex-M4F firmware that takes versor in with add_subdirectory,
# as a Zephyr/ESP-IDF/STM32 project would, and runs on QEMU's mps2-an386
# (the start-up code and linker script are tests/target/'s). make test-cmake
# builds it with cmake/arm-none-eabi-m4f.cmake and runs it.
cmake_minimum_required(VERSION 3.13)
project(versor_example C)

set(VERSOR_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../..")
add_subdirectory("${VERSOR_DIR}" versor)

add_executable(example.elf
    main.c
    "${VERSOR_DIR}/tests/target/startup.c"
    "${VERSOR_DIR}/tests/target/syscalls.c")
target_include_directories(example.elf PRIVATE "${VERSOR_DIR}/tests/target")
target_link_options(example.elf PRIVATE
    "-T${VERSOR_DIR}/tests/target/mps2-an386.ld" -u _printf_float -Wl,--gc-sections)
target_link_libraries(example.elf PRIVATE versor)

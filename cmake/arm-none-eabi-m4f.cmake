# CMake toolchain file: bare-metal Cortex-M4F with the GNU Arm toolchain
# (Debian gcc-arm-none-eabi + libnewlib-arm-none-eabi).
#   cmake -S . -B build-m4f -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi-m4f.cmake
# Copy it and change VERSOR_CPU_FLAGS for another core, e.g. Cortex-M7:
# -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar CACHE FILEPATH "")
set(CMAKE_RANLIB arm-none-eabi-ranlib CACHE FILEPATH "")

set(VERSOR_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(CMAKE_C_FLAGS_INIT "${VERSOR_CPU_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${VERSOR_CPU_FLAGS}")
# newlib-nano, no crt0: the firmware brings its own start-up (tests/target/).
set(CMAKE_EXE_LINKER_FLAGS_INIT "${VERSOR_CPU_FLAGS} --specs=nano.specs -nostartfiles")

# The compiler checks cannot link a program without a linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

# CMake toolchain file: bare-metal ARM Cortex-M4F with Debian's
# gcc-arm-none-eabi and libnewlib-arm-none-eabi (newlib-nano).
#
#   cmake -S . -B build-fw-arm -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake \
#         -DKINEMA_HOST=OFF -DCMAKE_BUILD_TYPE=MinSizeRel
#
# Core rules as compiler flags: no exceptions, no RTTI; size first (-Os),
# every function and object in its own section so that the linker drops what
# a configuration does not use (--gc-sections).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_RANLIB arm-none-eabi-ranlib)
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "arm-none-eabi-size")
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "arm-none-eabi-objcopy")
# No host OS to run a test executable on: try_compile builds static libraries.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(KINEMA_CORTEX_M4F_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(CMAKE_C_FLAGS_INIT "${KINEMA_CORTEX_M4F_FLAGS} -ffunction-sections -fdata-sections")
# -fno-threadsafe-statics: no guard calls for function-local statics (bare
# metal, one context); -fno-use-cxa-atexit: no destructor registry.
set(CMAKE_CXX_FLAGS_INIT "${KINEMA_CORTEX_M4F_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${KINEMA_CORTEX_M4F_FLAGS}")
set(CMAKE_C_FLAGS_MINSIZEREL_INIT "-Os -DNDEBUG")
set(CMAKE_CXX_FLAGS_MINSIZEREL_INIT "-Os -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE_INIT "-Os -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE_INIT "-Os -DNDEBUG")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs -Wl,--gc-sections")
# Link-time optimisation (CMake then archives with arm-none-eabi-gcc-ar):
# inlining and dead-code removal across the layers' libraries. It saves about
# 1 KB of flash on the pedometer (and makes it faster), but on the full
# pipeline it costs 1 KB more stack and 10 % more instructions per sample
# (README, "Firmware"), so it is a product's choice; off by default.
option(KINEMA_FW_LTO "Link-time optimisation for the Cortex-M4F build" OFF)
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ${KINEMA_FW_LTO})

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

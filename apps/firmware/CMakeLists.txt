# apps/firmware/: kinema on a Cortex-M4F board (QEMU's mps2-an386).
#
# Host build (KINEMA_HOST):
#   kinema_gen_recording   labelled log -> C array (recording.h)
#   fw_recording           a 20 s simulated walk (`kinema simulate walk_pocket
#                          --duration 20`) turned into recording_walk_pocket.c
#   kinema_fw_host         replay.c + that recording through the C API on the
#                          host: the reference the firmware is compared with
# Native build without the host side (-DKINEMA_HOST=OFF, a firmware
# configuration such as the pedometer's, -DKINEMA_FW_RECORDING=FILE.c):
#   kinema_fw_host         the host twin of that configuration's image
# Cross build (cmake/arm-none-eabi.cmake, -DKINEMA_HOST=OFF):
#   kinema_fw_size.elf     the size probe: engine + C API, no recording, no I/O
#   kinema_fw.elf          replay.c + the recording given as KINEMA_FW_RECORDING
#                          (the host build's recording_walk_pocket.c), output by
#                          semihosting; run by tests/apps/firmware_qemu_test.sh

set(fw_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(KINEMA_FW_RECORDING "" CACHE FILEPATH
    "C recording for kinema_fw.elf, or for kinema_fw_host in a native build without KINEMA_HOST (a host build's apps/firmware/recording_walk_pocket.c)")

function(kinema_fw_host_twin recording_c)
  add_executable(kinema_fw_host host_main.c replay.c storage.cpp activity_model.cpp ${recording_c})
  set_target_properties(kinema_fw_host PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(kinema_fw_host PRIVATE ${KINEMA_WARNINGS})
  target_link_libraries(kinema_fw_host PRIVATE embedded)
endfunction()

if(KINEMA_HOST)
  add_executable(kinema_gen_recording gen_recording.cpp)
  target_compile_options(kinema_gen_recording PRIVATE ${KINEMA_WARNINGS})
  target_link_libraries(kinema_gen_recording PRIVATE kinema_app)

  set(fw_log ${CMAKE_CURRENT_BINARY_DIR}/walk_pocket_20s.csv)
  set(fw_recording_c ${CMAKE_CURRENT_BINARY_DIR}/recording_walk_pocket.c)
  add_custom_command(OUTPUT ${fw_log}
    COMMAND kinema simulate walk_pocket --duration 20 --out ${fw_log}
    DEPENDS kinema
    COMMENT "Simulating the firmware's recording (walk_pocket, 20 s)")
  add_custom_command(OUTPUT ${fw_recording_c}
    COMMAND kinema_gen_recording ${fw_log} walk_pocket ${fw_recording_c}
    DEPENDS kinema_gen_recording ${fw_log}
    COMMENT "Compiling the recording into C")
  add_custom_target(fw_recording DEPENDS ${fw_recording_c})

  kinema_fw_host_twin(${fw_recording_c})
elseif(KINEMA_FW_RECORDING AND NOT CMAKE_CROSSCOMPILING)
  kinema_fw_host_twin(${KINEMA_FW_RECORDING})
endif()

if(CMAKE_SYSTEM_NAME STREQUAL "Generic" AND CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  set(fw_link_options -T${fw_dir}/mps2_an386.ld -nostartfiles)

  function(kinema_firmware name)
    add_executable(${name} ${ARGN})
    set_target_properties(${name} PROPERTIES SUFFIX ".elf" C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF LINK_DEPENDS ${fw_dir}/mps2_an386.ld)
    target_compile_options(${name} PRIVATE ${KINEMA_WARNINGS})
    target_link_options(${name} PRIVATE ${fw_link_options} -Wl,-Map=$<TARGET_FILE:${name}>.map)
    target_link_libraries(${name} PRIVATE embedded)
    add_custom_command(TARGET ${name} POST_BUILD COMMAND ${CMAKE_SIZE} -A $<TARGET_FILE:${name}>)
  endfunction()

  kinema_firmware(kinema_fw_size startup.c size_probe.c storage.cpp)
  if(KINEMA_FW_RECORDING)
    kinema_firmware(kinema_fw startup.c target_main.c replay.c storage.cpp activity_model.cpp ${KINEMA_FW_RECORDING})
  endif()
endif()

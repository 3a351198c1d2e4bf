# Every tests/<layer>/*_test.cpp is one GoogleTest executable registered with
# CTest; tests get KINEMA_DATA_DIR (../shared/data) and KINEMA_BINARY (the CLI).
find_package(GTest REQUIRED)
include(GoogleTest)

set(KINEMA_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Labelled recordings")

function(kinema_layer_tests layer)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    set(target ${layer}_${name})
    add_executable(${target} ${src})
    target_compile_options(${target} PRIVATE ${KINEMA_WARNINGS})
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${target} PRIVATE
      KINEMA_DATA_DIR="${KINEMA_DATA_DIR}"
      KINEMA_BINARY="$<TARGET_FILE:kinema>"
      KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
  endforeach()
endfunction()

kinema_layer_tests(engine engine)
kinema_layer_tests(features features engine)
kinema_layer_tests(classifiers classifiers features engine)
kinema_layer_tests(drivers drivers features engine)
kinema_layer_tests(apps kinema_app drivers engine)
# Evaluations on the real recordings (label "eval"); they skip without data.
kinema_layer_tests(eval kinema_app drivers engine)
foreach(layer apps eval)
  file(GLOB _t CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  foreach(src ${_t})
    get_filename_component(name ${src} NAME_WE)
    add_dependencies(${layer}_${name} kinema)
  endforeach()
endforeach()

if(KINEMA_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  add_executable(kinema_bench ${bench_sources})
  target_compile_options(kinema_bench PRIVATE ${KINEMA_WARNINGS})
  target_include_directories(kinema_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(kinema_bench PRIVATE KINEMA_DATA_DIR="${KINEMA_DATA_DIR}")
  target_link_libraries(kinema_bench PRIVATE drivers classifiers features engine benchmark::benchmark benchmark::benchmark_main)
endif()

if(KINEMA_FUZZ)
  add_executable(reader_fuzz fuzz/reader_fuzz.cpp)
  target_include_directories(reader_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(reader_fuzz PRIVATE drivers engine)
  # The whole engine (MotionEngine and the C API) on decoded sample streams,
  # and the writer of its seed corpus (simulated streams).
  add_executable(pipeline_fuzz fuzz/pipeline_fuzz.cpp)
  target_include_directories(pipeline_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  # -fno-sanitize=vptr: the core is built without RTTI (as under KINEMA_SANITIZE).
  target_compile_options(pipeline_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
  target_link_options(pipeline_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(pipeline_fuzz PRIVATE embedded)
  add_executable(pipeline_fuzz_seeds fuzz/pipeline_fuzz_seeds.cpp)
  target_include_directories(pipeline_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(pipeline_fuzz_seeds PRIVATE drivers engine)
  # The activity model file and the core running what it accepts (seeds:
  # tests/fuzz/corpus/model/, a hand-written model of each kind).
  add_executable(model_fuzz fuzz/model_fuzz.cpp)
  target_include_directories(model_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(model_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
  target_link_options(model_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(model_fuzz PRIVATE activity_training)
endif()

# The installed package is usable from another project (headers, config, kinema::engine).
add_test(NAME install_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR})

# The C API from C (tests/apps/capi_test.c: C99, only apps/embedded/kinema.h).
add_executable(apps_capi_test apps/capi_test.c)
set_target_properties(apps_capi_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(apps_capi_test PRIVATE ${KINEMA_WARNINGS})
target_include_directories(apps_capi_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(apps_capi_test PRIVATE embedded m)
add_test(NAME apps_capi_test COMMAND apps_capi_test)
set_tests_properties(apps_capi_test PROPERTIES LABELS apps)

# The firmware under QEMU against its host twin (skips without the cross
# compiler or qemu-system-arm); cross-builds into firmware-arm{,-pedometer}.
add_test(NAME firmware_qemu
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/firmware_qemu_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(firmware_qemu PROPERTIES LABELS firmware SKIP_RETURN_CODE 77 TIMEOUT 1200)

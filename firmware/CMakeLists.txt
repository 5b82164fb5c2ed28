# The ismc firmware: one application, two images (ismc-lpc1768.elf/.bin for the NXP LPC1768 board,
# ismc-mps2.elf for QEMU's mps2-an385). A separate CMake project, configured with the cross toolchain:
#   cmake -S firmware -B build/firmware -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/arm-none-eabi.cmake
# (`make firmware` at the top level does this, builds both images and prints their sizes).
cmake_minimum_required(VERSION 3.25)
project(ismc_firmware LANGUAGES C CXX)

if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "configure firmware/ with -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/arm-none-eabi.cmake")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(ISMC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(ISMC_FW ${CMAKE_CURRENT_SOURCE_DIR})

# Eigen is header-only: the host's headers serve the target (fixed-size only, EIGEN_NO_MALLOC).
find_path(ISMC_EIGEN_DIR Eigen/Core PATHS /usr/include/eigen3 /usr/local/include/eigen3
          NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH REQUIRED)

# Optimisation: -O2 (Release, the default: the control step is 12 % shorter than at -Os and the images stay far
# below the flash budget, docs/PERFORMANCE.md) or -Os (MinSizeRel); both keep NDEBUG (Eigen's index checks off).
set(CMAKE_CXX_FLAGS_MINSIZEREL "-Os -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_MINSIZEREL "-Os -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")

# The law the images run: a scenario keyword or stable name of the controller registry
# (include/ismc/control/registry.hpp), passed to firmware/app/config.hpp as a string, which resolves it at
# compile time and names the valid choices when it is none of them. The host's tests of the firmware
# (tests/firmware) expect ismc.
set(ISMC_FW_CONTROLLER ismc CACHE STRING "law of the images (a keyword or stable name of control/registry.hpp)")

# Budgets checked at link time (board linker scripts), on top of the chip's own 512 KB / 32 KB.
set(ISMC_FLASH_BUDGET 131072 CACHE STRING "largest flash image (bytes)")
set(ISMC_RAM_BUDGET 16384 CACHE STRING "largest .stack + .data + .bss (bytes)")
set(ISMC_STACK_SIZE 4096 CACHE STRING "stack size (bytes)")

# No heap: every allocator entry point is wrapped to a symbol that does not exist, so any use fails the link.
set(ISMC_NO_HEAP_WRAP malloc free calloc realloc memalign _malloc_r _free_r _calloc_r _realloc_r _memalign_r
                      _sbrk _sbrk_r)
list(TRANSFORM ISMC_NO_HEAP_WRAP PREPEND "-Wl,--wrap=")

add_library(ismc_fw_options INTERFACE)
target_include_directories(ismc_fw_options INTERFACE ${ISMC_ROOT}/include ${ISMC_FW})
target_include_directories(ismc_fw_options SYSTEM INTERFACE ${ISMC_EIGEN_DIR})
target_compile_definitions(ismc_fw_options INTERFACE EIGEN_NO_MALLOC EIGEN_NO_IO EIGEN_DONT_VECTORIZE
                                                    ISMC_FW_CONTROLLER="${ISMC_FW_CONTROLLER}")
target_compile_options(ismc_fw_options INTERFACE -g -Wall -Wextra -Wpedantic -Wdouble-promotion -fno-common)

# The board-independent part, compiled once for both images.
add_library(ismc_fw_app OBJECT
  ${ISMC_FW}/app/app.cpp
  ${ISMC_FW}/app/main.cpp
  ${ISMC_FW}/board/common/startup.cpp
  ${ISMC_FW}/board/common/runtime.cpp)
target_link_libraries(ismc_fw_app PUBLIC ismc_fw_options)

# MCU-safe headers: the only headers of include/ismc/ the images may include, directly or through another
# (docs/firmware-protocol.md, "MCU-safe headers"). Each is header-only and allocates nothing, throws nothing,
# does no I/O and reads no file format. The check below runs the compiler's dependency output over every
# firmware source and fails the build when any other header of include/ismc/ appears.
set(ISMC_MCU_SAFE_HEADERS
  ismc/core/fast_math.hpp ismc/core/fixed_point.hpp ismc/core/status.hpp ismc/core/types.hpp
  ismc/model/model.hpp ismc/model/link.hpp ismc/model/data.hpp ismc/model/iust6r_table.hpp
  ismc/kinematics/forward_kinematics.hpp
  ismc/dynamics/rnea.hpp ismc/dynamics/rnea_fixed.hpp ismc/dynamics/bias.hpp
  ismc/control/controller.hpp ismc/control/params.hpp ismc/control/mass_times.hpp
  ismc/control/pd_gravity.hpp ismc/control/computed_torque.hpp ismc/control/smc.hpp
  ismc/control/boundary_layer_smc.hpp ismc/control/ismc.hpp ismc/control/registry.hpp
  ismc/control/super_twisting.hpp ismc/control/adaptive_smc.hpp
  ismc/control/paper_gains.hpp
  ismc/drive/adc.hpp ismc/drive/motor_duty.hpp ismc/drive/velocity.hpp ismc/drive/speed_estimators.hpp
  ismc/link/crc16.hpp ismc/link/wire.hpp ismc/link/frame.hpp ismc/link/messages.hpp ismc/link/safety.hpp
  ismc/pipeline/sample_pipeline.hpp
  ismc/trajectory/quintic.hpp)

file(GLOB ISMC_FW_CHECK_SOURCES CONFIGURE_DEPENDS ${ISMC_FW}/app/*.cpp ${ISMC_FW}/board/*/*.cpp)
string(TOUPPER "${CMAKE_BUILD_TYPE}" ISMC_FW_BUILD_TYPE)
separate_arguments(ISMC_FW_CHECK_FLAGS UNIX_COMMAND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${ISMC_FW_BUILD_TYPE}}")
list(APPEND ISMC_FW_CHECK_FLAGS -std=c++20 -I${ISMC_ROOT}/include -I${ISMC_FW} -isystem ${ISMC_EIGEN_DIR}
     -DEIGEN_NO_MALLOC -DEIGEN_NO_IO -DEIGEN_DONT_VECTORIZE "-DISMC_FW_CONTROLLER=\"${ISMC_FW_CONTROLLER}\""
     -DISMC_HAS_SELFTEST=1)
set(ISMC_FW_CHECK_STAMP ${CMAKE_CURRENT_BINARY_DIR}/mcu_safe_headers.stamp)
set(ISMC_FW_CHECK_ARGS ${CMAKE_CURRENT_BINARY_DIR}/mcu_safe_headers_args.cmake)
file(CONFIGURE OUTPUT ${ISMC_FW_CHECK_ARGS} CONTENT [==[
set(CXX [[@CMAKE_CXX_COMPILER@]])
set(FLAGS [[@ISMC_FW_CHECK_FLAGS@]])
set(SOURCES [[@ISMC_FW_CHECK_SOURCES@]])
set(INCLUDE_ROOT [[@ISMC_ROOT@/include]])
set(ALLOWED [[@ISMC_MCU_SAFE_HEADERS@]])
set(STAMP [[@ISMC_FW_CHECK_STAMP@]])
set(DEPFILE [[@ISMC_FW_CHECK_STAMP@.d]])
]==] @ONLY)
add_custom_command(OUTPUT ${ISMC_FW_CHECK_STAMP}
  COMMAND ${CMAKE_COMMAND} -DARGS=${ISMC_FW_CHECK_ARGS} -P ${ISMC_FW}/cmake/check_mcu_safe.cmake
  DEPENDS ${ISMC_FW}/cmake/check_mcu_safe.cmake ${ISMC_FW_CHECK_ARGS} ${ISMC_FW_CHECK_SOURCES}
  DEPFILE ${ISMC_FW_CHECK_STAMP}.d
  COMMENT "Checking that the firmware includes only MCU-safe headers of include/ismc"
  VERBATIM)
add_custom_target(ismc_fw_mcu_safe_headers ALL DEPENDS ${ISMC_FW_CHECK_STAMP})
add_dependencies(ismc_fw_app ismc_fw_mcu_safe_headers)

find_program(ISMC_QEMU qemu-system-arm)
enable_testing()

function(ismc_image board selftest)
  set(image ismc-${board})
  file(GLOB board_sources CONFIGURE_DEPENDS ${ISMC_FW}/board/${board}/*.cpp)
  add_executable(${image} ${board_sources} ${ISMC_FW}/app/selftest.cpp $<TARGET_OBJECTS:ismc_fw_app>)
  set_target_properties(${image} PROPERTIES SUFFIX ".elf")
  target_link_libraries(${image} PRIVATE ismc_fw_options)
  target_compile_definitions(${image} PRIVATE ISMC_HAS_SELFTEST=${selftest})
  set(ld ${ISMC_FW}/board/${board}/${board}.ld)
  target_link_options(${image} PRIVATE
    -T${ld} -L${ISMC_FW}/board/common
    -Wl,--defsym=__flash_budget=${ISMC_FLASH_BUDGET} -Wl,--defsym=__ram_budget=${ISMC_RAM_BUDGET}
    -Wl,--defsym=__stack_size=${ISMC_STACK_SIZE}
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${image}.map -Wl,--print-memory-usage
    ${ISMC_NO_HEAP_WRAP})
  target_link_libraries(${image} PRIVATE m)
  set_property(TARGET ${image} APPEND PROPERTY LINK_DEPENDS ${ld} ${ISMC_FW}/board/common/sections.ld
                                                        ${ISMC_FW}/board/common/vectors.ld)
  add_custom_command(TARGET ${image} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DOBJCOPY=${CMAKE_OBJCOPY} -DELF=$<TARGET_FILE:${image}>
            -P ${ISMC_FW}/cmake/check_image.cmake
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${image}> ${CMAKE_CURRENT_BINARY_DIR}/${image}.bin
    COMMAND ${CMAKE_SIZE} -A $<TARGET_FILE:${image}>
    VERBATIM)
endfunction()

ismc_image(lpc1768 0)
ismc_image(mps2 1)

# Boots the mps2 image in QEMU and runs its self-test (exact instruction counts under -icount).
if(ISMC_QEMU)
  add_test(NAME mps2_selftest
           COMMAND ${CMAKE_COMMAND} -DQEMU=${ISMC_QEMU} -DELF=$<TARGET_FILE:ismc-mps2> -P ${ISMC_FW}/cmake/run_selftest.cmake)
  set_tests_properties(mps2_selftest PROPERTIES TIMEOUT 120)
endif()

# The MCU-safe header check refuses a source that includes a host-only header (firmware/cmake/mcu_safe_probe.cpp).
set(ISMC_FW_PROBE_ARGS ${CMAKE_CURRENT_BINARY_DIR}/mcu_safe_probe_args.cmake)
set(ISMC_FW_PROBE_SOURCES ${ISMC_FW}/cmake/mcu_safe_probe.cpp)
set(ISMC_FW_PROBE_STAMP ${CMAKE_CURRENT_BINARY_DIR}/mcu_safe_probe.stamp)
file(CONFIGURE OUTPUT ${ISMC_FW_PROBE_ARGS} CONTENT [==[
set(CXX [[@CMAKE_CXX_COMPILER@]])
set(FLAGS [[@ISMC_FW_CHECK_FLAGS@]])
set(SOURCES [[@ISMC_FW_PROBE_SOURCES@]])
set(INCLUDE_ROOT [[@ISMC_ROOT@/include]])
set(ALLOWED [[@ISMC_MCU_SAFE_HEADERS@]])
set(STAMP [[@ISMC_FW_PROBE_STAMP@]])
set(DEPFILE [[@ISMC_FW_PROBE_STAMP@.d]])
]==] @ONLY)
add_test(NAME mcu_safe_check_rejects_host_headers
         COMMAND ${CMAKE_COMMAND} -DARGS=${ISMC_FW_PROBE_ARGS} -P ${ISMC_FW}/cmake/check_mcu_safe.cmake)
set_tests_properties(mcu_safe_check_rejects_host_headers PROPERTIES
                     PASS_REGULAR_EXPRESSION "ismc/model/description.hpp \\(read by")

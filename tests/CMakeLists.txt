find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

# One test program per folder of tests/ (tests/dynamics -> test_dynamics); each *_test.cpp in it is a
# translation unit of that program. Folders mirror include/ismc/.
file(GLOB ISMC_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${ISMC_TEST_DIRS})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(name ${dir} NAME)
  if(name STREQUAL "support")
    continue()
  endif()
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  if(NOT srcs)
    continue()
  endif()
  add_executable(test_${name} ${srcs})
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(test_${name} PRIVATE ismc_host GTest::gtest GTest::gtest_main ${orocos_kdl_LIBRARIES}
                        mujoco::mujoco)  # MuJoCo: an independent reference (URDF import, forward dynamics)
  target_compile_options(test_${name} PRIVATE ${ISMC_WARNINGS})
  target_compile_definitions(test_${name} PRIVATE
    ISMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ISMC_BINARY="$<TARGET_FILE:ismc>" ISMC_SANITIZED=$<BOOL:${ISMC_SANITIZE}>)
  add_dependencies(test_${name} ismc)
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The folders form layers without a cycle, and docs/architecture/layers.dot is the picture of the includes.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Architecture.Layers
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers --dot
                 ${PROJECT_SOURCE_DIR}/docs/architecture/layers.dot)

# The firmware build's MCU-safe include check refuses a host-only header (the firmware project's own test,
# firmware/cmake/mcu_safe_probe.cpp), run here so that `make test` covers it. The firmware tree is the one
# `make firmware` builds beside the Release tree.
add_test(NAME Firmware.McuSafeCheckRejectsHostHeaders
         COMMAND sh -c "for d in '${CMAKE_BINARY_DIR}/firmware' '${PROJECT_SOURCE_DIR}/build/firmware'; do \
if [ -f \"$d/CTestTestfile.cmake\" ]; then exec ctest --test-dir \"$d\" -R mcu_safe --output-on-failure; fi; done; \
echo 'no firmware build (make firmware)'; exit 1")

# `ismc pil --qemu` under SIGINT, SIGTERM, SIGHUP and SIGKILL at seeded random moments: it ends as the signal
# would, no process it started outlives it, no output and no temporary folder is left (tests/pil/pil_signal_check.py;
# skipped, exit 77, without qemu-system-arm).
add_test(NAME PilCli.SignalsLeaveNoEmulatorTempFolderOrOutput
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pil/pil_signal_check.py
                 --ismc $<TARGET_FILE:ismc> --source ${PROJECT_SOURCE_DIR}
                 --firmware-dir ${CMAKE_BINARY_DIR}/firmware --firmware-dir ${PROJECT_SOURCE_DIR}/build/firmware)
set_tests_properties(PilCli.SignalsLeaveNoEmulatorTempFolderOrOutput PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# `ismc sweep` from the command line: an interrupted sweep resumes to the same runs.csv, and (with MPI, in the
# Release tree: Open MPI's own allocations are not this project's to sanitize) 2 ranks write the 2-thread
# run's runs.csv.
add_test(NAME SweepCli.InterruptedSweepResumesToTheSameRunsCsv
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign/sweep_cli_check.py
                 --ismc $<TARGET_FILE:ismc> --source ${PROJECT_SOURCE_DIR} interrupted)
if(ISMC_HAVE_MPI AND NOT ISMC_SANITIZE)
  find_program(ISMC_MPIEXEC NAMES mpiexec mpirun HINTS ${MPIEXEC_EXECUTABLE})
  if(ISMC_MPIEXEC)
    add_test(NAME SweepCli.TwoMpiRanksWriteTheThreadRunsRunsCsv
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign/sweep_cli_check.py
                     --ismc $<TARGET_FILE:ismc> --source ${PROJECT_SOURCE_DIR} --mpiexec ${ISMC_MPIEXEC} mpi)
  endif()
endif()

# report.html as a reader sees it (tests/apps/report_browser_check.py): opened in headless Chromium, every
# image loads, no console error, exception or failed load, no link to a missing local file; a full-page
# screenshot goes to report_browser/report.png in this folder. The report is made once by its own ismc reproduce
# (a CTest fixture; the GoogleTest report test removes its folder), in the Release tree only, as
# ReproduceReport.FullRunWritesAConsistentReport. TheCheckFindsAFaultyPage proves that the check fails on tiny
# faulty pages. Both are skipped (exit 77) without Chromium (scripts/install-deps installs it).
if(NOT ISMC_SANITIZE)
  find_program(ISMC_CHROMIUM NAMES chromium chromium-browser google-chrome)
  set(ismc_report_browser_dir ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
  set(ismc_chromium chromium)  # not found: the check looks on PATH at run time, and skips
  if(ISMC_CHROMIUM)
    set(ismc_chromium ${ISMC_CHROMIUM})
  endif()
  set(ismc_report_browser_check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/apps/report_browser_check.py
      --chromium ${ismc_chromium})
  add_test(NAME ReportBrowser.TheReportLoadsCleanlyInChromium
           COMMAND ${ismc_report_browser_check} check ${ismc_report_browser_dir}/rep/report.html
                   --screenshot ${ismc_report_browser_dir}/report.png)
  add_test(NAME ReportBrowser.TheCheckFindsAFaultyPage
           COMMAND ${ismc_report_browser_check} self-test --out ${ismc_report_browser_dir}/self_test)
  set_tests_properties(ReportBrowser.TheReportLoadsCleanlyInChromium ReportBrowser.TheCheckFindsAFaultyPage
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  if(ISMC_CHROMIUM)  # without a browser the check is skipped, so the report is not made for it
    add_test(NAME ReportBrowser.ReproduceTheReport
             COMMAND $<TARGET_FILE:ismc> reproduce --out ${ismc_report_browser_dir}/rep)
    set_tests_properties(ReportBrowser.ReproduceTheReport PROPERTIES FIXTURES_SETUP ismc_report_browser TIMEOUT 600)
    set_tests_properties(ReportBrowser.TheReportLoadsCleanlyInChromium
                         PROPERTIES FIXTURES_REQUIRED ismc_report_browser)
  endif()
endif()

# The Python module (python/, docs/python.md): its pytest files, with the module of this tree on PYTHONPATH
# and the ismc program beside it. Not in the sanitizer tree, where the module is not built.
if(TARGET ismc_python)
  add_test(NAME Python.Module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Module PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ISMC_BINARY=$<TARGET_FILE:ismc>;ISMC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The installed package: `cmake --install` of this tree into a fresh prefix, a consumer project built against it
# with find_package(ismc), and the installed Python package imported from it (tests/package/check_package.py).
# Release tree only.
if(NOT ISMC_SANITIZE)
  set(ismc_package_python_args)
  if(TARGET ismc_python)
    set(ismc_package_python_args --python ${Python3_EXECUTABLE} --python-dir ${ISMC_PYTHON_INSTALL_DIR})
  endif()
  add_test(NAME Package.ConsumerBuildsAgainstTheInstalledPrefix
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package/check_package.py
                   --build ${CMAKE_BINARY_DIR} --source ${PROJECT_SOURCE_DIR} --cxx ${CMAKE_CXX_COMPILER}
                   --generator ${CMAKE_GENERATOR}
                   ${ismc_package_python_args})
  set_tests_properties(Package.ConsumerBuildsAgainstTheInstalledPrefix PROPERTIES TIMEOUT 600)
endif()

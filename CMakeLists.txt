cmake_minimum_required(VERSION 3.25)
project(ismc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ISMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISMC_BUILD_TESTS "Build the tests" ON)
option(ISMC_BUILD_BENCH "Build the benchmarks" ON)

include(GNUInstallDirs)  # CMAKE_INSTALL_INCLUDEDIR, ... of the install rules (cmake/IsmcInstall.cmake)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Our own code is held to warning-free under these flags. No -march=native: Debian's Eigen-based
# libraries (KDL) are built for the generic x86-64 ABI and mixing alignments breaks them.
set(ISMC_WARNINGS -Wall -Wextra -Wpedantic)
if(ISMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(TBB REQUIRED)
find_package(NLopt REQUIRED)  # derivative-free optimisers of `ismc tune` (campaign/tune.hpp)
find_package(urdfdom REQUIRED)  # URDF robot descriptions (io/urdf_model.hpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # urdfdom's XML parser, read for line numbers
find_package(mujoco 2.2 REQUIRED)  # the independent plant of `plant.engine: mujoco`

# Header-only core: model, kinematics, dynamics, control. Usable on the host and the microcontroller.
add_library(ismc_core INTERFACE)
target_include_directories(ismc_core INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ismc_core INTERFACE Eigen3::Eigen)

# The fuzz targets (tests/fuzz, docs/reliability.md) are a tree of their own, compiled by clang with libFuzzer
# and the sanitizers; it builds the targets and the library sources they reach, nothing else.
option(ISMC_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang)" OFF)
if(ISMC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ISMC_FUZZ=ON needs clang (libFuzzer), found ${CMAKE_CXX_COMPILER_ID}: configure a tree "
                        "of its own with CXX=clang++-14 (make test-fuzz)")
  endif()
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

# Host-only compiled code: file formats, built-in robots, simulator, analysis, reports.
file(GLOB_RECURSE ISMC_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ismc_host STATIC ${ISMC_HOST_SOURCES})
# Position-independent: the Python module (a shared object) links it, and so may a consumer's shared library.
set_target_properties(ismc_host PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ismc_host PUBLIC ismc_core yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
target_link_libraries(ismc_host PRIVATE TBB::tbb)  # the host's thread pool (run/parallel.hpp)
target_link_libraries(ismc_host PRIVATE NLopt::nlopt)  # gain design (src/campaign/tune.cpp)
target_link_libraries(ismc_host PRIVATE ${urdfdom_LIBRARIES} PkgConfig::TINYXML)  # src/io/urdf_model.cpp
target_include_directories(ismc_host PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(ismc_host PRIVATE mujoco::mujoco)  # src/sim/mujoco_plant.cpp
# MPI (optional): `ismc sweep` over several ranks (campaign/sweep.hpp). Without it a sweep runs on one process.
set(MPI_CXX_SKIP_MPICXX ON)  # the C interface only, not the deprecated C++ bindings
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(ismc_host PRIVATE MPI::MPI_CXX)
  set_source_files_properties(src/campaign/mpi_session.cpp PROPERTIES COMPILE_DEFINITIONS ISMC_HAVE_MPI=1)
else()
  set_source_files_properties(src/campaign/mpi_session.cpp PROPERTIES COMPILE_DEFINITIONS ISMC_HAVE_MPI=0)
endif()
set(ISMC_HAVE_MPI ${MPI_CXX_FOUND})
target_compile_options(ismc_host PRIVATE ${ISMC_WARNINGS})
# The double dynamics and kinematics kernels are compiled once, in the library (src/dynamics/kernels_<N>.cpp,
# one joint count per file); everything that links it calls them instead of compiling them again.
target_compile_definitions(ismc_host PUBLIC ISMC_EXTERN_TEMPLATES=1)
# The sanitizer tree is compiled at -O1 (Makefile, ASAN_CXX_FLAGS); the files where closed-loop runs spend their
# time keep -O2 there.
if(ISMC_SANITIZE)
  file(GLOB ISMC_KERNEL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/dynamics/kernels_*.cpp)
  set_source_files_properties(src/sim/closed_loop.cpp src/run/run_scenario.cpp ${ISMC_KERNEL_SOURCES}
                              PROPERTIES COMPILE_OPTIONS -O2)
endif()

file(GLOB ISMC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/ismc/*.cpp)
add_executable(ismc ${ISMC_APP_SOURCES})
target_link_libraries(ismc PRIVATE ismc_host CLI11::CLI11)
target_compile_options(ismc PRIVATE ${ISMC_WARNINGS})

# The Python module (python/, docs/python.md). Not in the sanitizer tree: a sanitized extension does not load
# into an interpreter that was not built with the sanitizers.
option(ISMC_BUILD_PYTHON "Build the Python module ismc" ON)
if(ISMC_BUILD_PYTHON AND NOT ISMC_SANITIZE)
  add_subdirectory(python)
endif()

# Installing: headers, libraries, the program, the Python package and the CMake package (cmake/IsmcInstall.cmake).
include(cmake/IsmcInstall.cmake)

if(ISMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ISMC_BUILD_BENCH AND NOT ISMC_SANITIZE)
  add_subdirectory(bench)
endif()

cmake_minimum_required(VERSION 3.25)
project(icedem VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Discrete element simulation of level ice acting on offshore structures")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ICEDEM_WERROR "Treat compiler warnings as errors" ON)
option(ICEDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ICEDEM_BUILD_TESTS "Build the test suite" ON)
option(ICEDEM_BUILD_BENCH "Build the benchmarks" ON)
option(ICEDEM_NATIVE "Optimise for this machine's processor (-march=native)" OFF)
# libFuzzer targets of the readers (fuzz/, docs/fuzzing.md): clang with -fsanitize=fuzzer,
# address and undefined; the `fuzz` preset sets it
option(ICEDEM_FUZZ "Build the fuzz targets (clang, libFuzzer, ASan + UBSan)" OFF)
# the Python module (python/): not in sanitizer builds (an interpreter cannot load their runtime)
if(ICEDEM_SANITIZE OR ICEDEM_FUZZ)
  set(python_default OFF)
else()
  set(python_default ON)
endif()
option(ICEDEM_PYTHON "Build the Python module (import icedem)" ${python_default})
# Debian's packages (numpy, matplotlib, pytest) are installed for the system interpreter: it is
# preferred to a python3 that comes first in PATH (pyenv, a virtual environment)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module")
endif()

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(xsimd CONFIG REQUIRED)  # the bond kernel's SIMD batches
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# CGAL (header-only, Debian's libcgal-dev) for the regular triangulation of random sheets, used
# in one translation unit only; its exact predicates need GMP and MPFR. The CGAL::CGAL target is
# not linked: it would change the compile flags of the whole library.
find_package(CGAL CONFIG REQUIRED)
find_library(ICEDEM_GMP gmp REQUIRED)
find_library(ICEDEM_MPFR mpfr REQUIRED)

add_library(icedem_warnings INTERFACE)
target_compile_options(icedem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${ICEDEM_WERROR}>:-Werror>)
if(ICEDEM_SANITIZE)
  target_compile_options(icedem_warnings INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(icedem_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(ICEDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ICEDEM_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  # the library is instrumented for coverage; the targets link libFuzzer's main (fuzz/)
  target_compile_options(icedem_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(icedem_warnings INTERFACE -fsanitize=address,undefined)
endif()

# the plotting scripts (run with Python), the sweep's base scenario and the HSVA case (the cone
# benchmark's) are built into the program
file(READ src/icedem/run/report.py ICEDEM_REPORT_SCRIPT)
file(READ src/icedem/run/sweep_plot.py ICEDEM_SWEEP_SCRIPT)
file(READ scenarios/three-point-bending.toml ICEDEM_BENDING_SCENARIO)
file(READ scenarios/hsva-1010.toml ICEDEM_HSVA_SCENARIO)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS src/icedem/run/report.py
             src/icedem/run/sweep_plot.py scenarios/three-point-bending.toml
             scenarios/hsva-1010.toml)
configure_file(src/icedem/run/builtin_files.cpp.in ${CMAKE_BINARY_DIR}/generated/builtin_files.cpp
               @ONLY)
# the tool's own calibration fits (icedem calibrate sweep for each packing and strength scatter,
# docs/models.md) are built in
# (a sheet's default is the first listed for its packing and scatter; the others are named by
# ice.calibration = "built-in:FILE")
set(ICEDEM_FIT_FILES fit.json fit-hexagonal.json fit-random.json fit-random-weibull5.json
                     fit-random-weibull5-2layers.json fit-random-weibull5-cantilever.json)
set(ICEDEM_BUILTIN_FITS "")
foreach(fit_file ${ICEDEM_FIT_FILES})
  file(READ data/calibration/${fit_file} fit_text)
  string(APPEND ICEDEM_BUILTIN_FITS
         "    {\"data/calibration/${fit_file}\", R\"icedem_fit(${fit_text})icedem_fit\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS data/calibration/${fit_file})
endforeach()
configure_file(src/icedem/calibration/builtin_fit.cpp.in
               ${CMAKE_BINARY_DIR}/generated/builtin_fit.cpp @ONLY)
configure_file(src/icedem/version.hpp.in ${CMAKE_BINARY_DIR}/generated/icedem/version.hpp @ONLY)
# the version with the git revision, refreshed by every build (only rewritten when it changes)
set(ICEDEM_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(icedem_revision
  BYPRODUCTS ${ICEDEM_VERSION_CPP}
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${ICEDEM_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  COMMENT "icedem version and git revision"
  VERBATIM)

add_library(icedem_core STATIC
  src/icedem/core/bonds.cpp
  src/icedem/core/memory.cpp
  src/icedem/core/parallel.cpp
  src/icedem/engine/simulation.cpp
  src/icedem/engine/water_loads.cpp
  src/icedem/engine/timestep.cpp
  src/icedem/engine/communicator.cpp
  src/icedem/engine/decomposition.cpp
  src/icedem/models/damping.cpp
  src/icedem/models/strength_scatter.cpp
  src/icedem/models/spring_mount.cpp
  src/icedem/neighbor/neighbor_list.cpp
  src/icedem/geometry/revolved.cpp
  src/icedem/geometry/mesh.cpp
  src/icedem/io/stl.cpp
  src/icedem/io/vtk.cpp
  src/icedem/io/checkpoint.cpp
  src/icedem/io/atomic_file.cpp
  src/icedem/io/output_folder.cpp
  src/icedem/io/records.cpp
  src/icedem/scenario/scenario.cpp
  src/icedem/scenario/mount_check.cpp
  src/icedem/scenario/resolved.cpp
  src/icedem/scenario/schema.cpp
  src/icedem/scenario/schema_run.cpp
  src/icedem/scenario/schema_io.cpp
  src/icedem/scenario/schema_markdown.cpp
  src/icedem/scenario/model.cpp
  src/icedem/analysis/peaks.cpp
  src/icedem/analysis/psd.cpp
  src/icedem/analysis/iso19906.cpp
  src/icedem/analysis/load_analysis.cpp
  src/icedem/analysis/statistics.cpp
  src/icedem/analysis/breaking.cpp
  src/icedem/generate/sheet.cpp
  src/icedem/generate/bonding.cpp
  src/icedem/generate/random_sheet.cpp
  src/icedem/generate/triangulation.cpp
  src/icedem/generate/bench_sheet.cpp
  src/icedem/calibration/bending.cpp
  src/icedem/calibration/strength_fit.cpp
  src/icedem/run/bending_run.cpp
  src/icedem/run/sweep.cpp
  src/icedem/run/ensemble.cpp
  src/icedem/run/ice_run.cpp
  ${CMAKE_BINARY_DIR}/generated/builtin_fit.cpp
  ${CMAKE_BINARY_DIR}/generated/builtin_files.cpp
  ${ICEDEM_VERSION_CPP}
  src/icedem/run/python.cpp
  src/icedem/run/report.cpp
)
add_dependencies(icedem_core icedem_revision)
target_include_directories(icedem_core PUBLIC src ${CMAKE_BINARY_DIR}/generated)
# xsimd's headers only: Debian's package config also names xtl (for complex batches), not needed
target_include_directories(icedem_core PRIVATE
                           $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
if(ICEDEM_PYTHON)
  set_target_properties(icedem_core PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into _core
endif()
if(ICEDEM_NATIVE)
  target_compile_options(icedem_core PUBLIC -march=native)
endif()
# sqrt without errno lets the compiler keep square roots inline and hoist loop invariants
target_compile_options(icedem_core PRIVATE -fno-math-errno)
# GCC 12 takes the "undefined" source vector of its AVX-512 intrinsics for an uninitialised one
set_source_files_properties(src/icedem/engine/simulation.cpp src/icedem/engine/water_loads.cpp
                            PROPERTIES COMPILE_OPTIONS
                            "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized;-Wno-uninitialized>")
target_link_libraries(icedem_core PUBLIC OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json
                      tomlplusplus::tomlplusplus PkgConfig::FFTW3
                      PRIVATE icedem_warnings ${ICEDEM_MPFR} ${ICEDEM_GMP})

add_executable(icedem
  apps/icedem/main.cpp
  apps/icedem/cmd_bench.cpp
  apps/icedem/cmd_run.cpp
  apps/icedem/cmd_check.cpp
  apps/icedem/cmd_analyze.cpp
  apps/icedem/cmd_report.cpp
  apps/icedem/cmd_calibrate.cpp
  apps/icedem/cmd_schema.cpp
  apps/icedem/cmd_ensemble.cpp
  apps/icedem/mpi_world.cpp
  apps/icedem/options.cpp
)
target_link_libraries(icedem PRIVATE icedem_core icedem_warnings CLI11::CLI11)
# MPI (OpenMPI from Debian, libopenmpi-dev): only the command line links it, for the ranks of an
# ensemble (apps/icedem/mpi_world.hpp); the library and a run without mpirun know nothing of it
option(ICEDEM_MPI "Build the command line with MPI where it is found" ON)
if(ICEDEM_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(ICEDEM_MPI AND MPI_CXX_FOUND)
  target_link_libraries(icedem PRIVATE MPI::MPI_CXX)
  target_compile_definitions(icedem PRIVATE ICEDEM_HAVE_MPI=1)
  message(STATUS "icedem: MPI ${MPI_CXX_VERSION} (mpirun -np N icedem ensemble ...)")
else()
  message(STATUS "icedem: without MPI (install libopenmpi-dev for mpirun -np N icedem ensemble)")
endif()
set(ICEDEM_WITH_MPI ${MPI_CXX_FOUND} CACHE INTERNAL "icedem is linked with MPI")

if(ICEDEM_PYTHON)
  add_subdirectory(python)
endif()
if(ICEDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ICEDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ICEDEM_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

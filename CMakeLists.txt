cmake_minimum_required(VERSION 3.20)
project(stillgrid LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The layer libraries link into the Python module too (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# The solver never reads errno, and without this GCC will not vectorise a loop holding std::sqrt
# (the result is the same IEEE square root either way). Contraction into fused multiply-adds stays
# off, so that vector code of any width gives the same bits as the scalar code.
add_compile_options(-fno-math-errno -ffp-contract=off)
# The flow solver's kernels (src/solver and the physics headers it inlines) are compute-bound:
# compiled for the build machine's own instruction set (AVX2, AVX-512) they run far faster than
# with the x86-64 baseline (SSE2), and give the same results (docs/performance.md). Turn this off
# for a binary that must run on other machines.
option(STILLGRID_NATIVE "Compile the flow solver for the build machine's instruction set" ON)

# The data the cases and tests read (AGARD 445.6 modes, section ordinates, flutter tables) is
# carried by the repository (data/README.md gives its sources); "@data/..." in a case names it.
set(STILLGRID_DATA_DIR "${CMAKE_SOURCE_DIR}/data")

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMP REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_path(CGNS_INCLUDE_DIR cgnslib.h REQUIRED)
find_library(CGNS_LIBRARY cgns REQUIRED)
find_package(GTest REQUIRED)
# Distributed runs (docs/cluster.md): built with MPI when it is installed (`make`'s dependency step
# installs Open MPI); without it the build is the same solver on one rank.
option(STILLGRID_MPI "Build with MPI when it is found" ON)
if(STILLGRID_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
find_package(benchmark REQUIRED)

add_compile_options(-Wall -Wextra)

# Hardening builds (`make sanitize`, `make fuzz`): ASan + UBSan on every target, stopping at the
# first UBSan report; the fuzz build also instruments the layer libraries for libFuzzer.
option(STILLGRID_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(STILLGRID_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang++)" OFF)
if(STILLGRID_SANITIZE OR STILLGRID_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(STILLGRID_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STILLGRID_FUZZ needs clang++ (configure with CC=clang CXX=clang++)")
  endif()
  # -Wno-pass-failed: `omp simd` loops that the sanitizer instrumentation keeps from vectorizing.
  add_compile_options(-fsanitize=fuzzer-no-link -Wno-pass-failed)
endif()

# One static library per layer; each links only the layers below it (DESIGN.md §6), so an
# upward include fails to link.
function(sg_layer name)
  cmake_parse_arguments(L "" "" "DIRS;DEPS" ${ARGN})
  set(srcs)
  foreach(d ${L_DIRS})
    file(GLOB s CONFIGURE_DEPENDS src/${d}/*.cpp)
    list(APPEND srcs ${s})
  endforeach()
  list(FILTER srcs EXCLUDE REGEX "src/app/main\\.cpp$")
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC src)
  target_link_libraries(${name} PUBLIC ${L_DEPS})
endfunction()

sg_layer(sg_core DIRS core par DEPS fmt::fmt OpenMP::OpenMP_CXX)
if(MPI_CXX_FOUND)
  # Only par/comm.cpp names MPI.
  target_link_libraries(sg_core PUBLIC MPI::MPI_CXX)
  set_source_files_properties(src/par/comm.cpp PROPERTIES COMPILE_DEFINITIONS STILLGRID_MPI)
endif()
target_compile_definitions(sg_core PUBLIC
  STILLGRID_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  STILLGRID_DATA_DIR="${STILLGRID_DATA_DIR}")
sg_layer(sg_mesh DIRS mesh DEPS sg_core)
sg_layer(sg_gridgen DIRS gridgen DEPS sg_mesh)
sg_layer(sg_gridio DIRS gridio DEPS sg_mesh ${CGNS_LIBRARY} ${HDF5_C_LIBRARIES})
target_include_directories(sg_gridio PUBLIC ${CGNS_INCLUDE_DIR} PRIVATE ${HDF5_INCLUDE_DIRS})
sg_layer(sg_solver DIRS flow numerics bc solver DEPS sg_mesh)
if(STILLGRID_NATIVE)
  target_compile_options(sg_solver PRIVATE -march=native)
endif()
sg_layer(sg_motion DIRS motion DEPS sg_mesh)
sg_layer(sg_structure DIRS structure DEPS sg_gridgen Eigen3::Eigen)
sg_layer(sg_unsteady DIRS unsteady DEPS sg_solver sg_motion)
sg_layer(sg_coupling DIRS coupling DEPS sg_unsteady sg_structure)
sg_layer(sg_io DIRS io DEPS sg_coupling sg_unsteady sg_gridgen sg_gridio tomlplusplus::tomlplusplus
         nlohmann_json::nlohmann_json)
sg_layer(sg_driver DIRS driver DEPS sg_io)
# The measurements of `stillgrid bench`, beside the driver: Google Benchmark stays out of the
# library that Python binds.
sg_layer(sg_bench DIRS bench DEPS sg_io benchmark::benchmark)
# The bench's peak-flop loop: the solver's instruction set, with fused multiply-adds.
set_source_files_properties(src/bench/peak.cpp PROPERTIES COMPILE_OPTIONS
  "$<$<BOOL:${STILLGRID_NATIVE}>:-march=native>;-ffp-contract=fast")
sg_layer(sg_app DIRS app DEPS sg_driver sg_bench CLI11::CLI11)

add_executable(stillgrid src/app/main.cpp)
target_link_libraries(stillgrid PRIVATE sg_app)

# The Python module (python/): `stillgrid` in build/python, importable with
# PYTHONPATH=build/python; built when pybind11 is installed (`make`'s dependency step installs it).
set(PYBIND11_FINDPYTHON ON)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, which has NumPy and pytest
endif()
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND)
  set(STILLGRID_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/stillgrid)
  pybind11_add_module(stillgrid_python NO_EXTRAS python/_core.cpp)
  set_target_properties(stillgrid_python PROPERTIES OUTPUT_NAME _core
                        LIBRARY_OUTPUT_DIRECTORY ${STILLGRID_PYTHON_DIR})
  target_link_libraries(stillgrid_python PRIVATE sg_driver)
  target_compile_definitions(stillgrid_python PRIVATE STILLGRID_EXE="$<TARGET_FILE:stillgrid>")
  add_dependencies(stillgrid_python stillgrid)
  # The package's .py files beside the module, each copied again whenever it changes (a copy
  # after the module's link alone left an edited file stale until the C++ side was rebuilt).
  file(GLOB STILLGRID_PY_SOURCES CONFIGURE_DEPENDS python/stillgrid/*.py)
  set(STILLGRID_PY_COPIES)
  foreach(py ${STILLGRID_PY_SOURCES})
    get_filename_component(name ${py} NAME)
    add_custom_command(OUTPUT ${STILLGRID_PYTHON_DIR}/${name}
                       COMMAND ${CMAKE_COMMAND} -E copy ${py} ${STILLGRID_PYTHON_DIR}/${name}
                       DEPENDS ${py})
    list(APPEND STILLGRID_PY_COPIES ${STILLGRID_PYTHON_DIR}/${name})
  endforeach()
  add_custom_target(stillgrid_python_files ALL DEPENDS ${STILLGRID_PY_COPIES}
                    COMMENT "Python package in ${CMAKE_BINARY_DIR}/python")
  add_dependencies(stillgrid_python_files stillgrid_python)
else()
  message(STATUS "pybind11 not found: the Python module is not built")
endif()

enable_testing()
include(GoogleTest)
# sg_test(<label> <file> <layers...>): one executable per test file, labelled unit (fast
# properties), verification (orders, conservation), regression (stored values) or validation (long
# runs, `make validate` only).
function(sg_test label file)
  get_filename_component(stem ${file} NAME_WE)
  add_executable(${stem} tests/${label}/${file})
  target_link_libraries(${stem} PRIVATE ${ARGN} GTest::gtest_main)
  gtest_discover_tests(${stem} PROPERTIES LABELS ${label}
                       WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
include(tests/tests.cmake)
if(pybind11_FOUND)
  # The Python tests (pytest), one ctest test, run with the module of this build.
  add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                               ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python PROPERTIES LABELS unit WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_NUM_THREADS=1")
endif()

if(STILLGRID_FUZZ)
  add_subdirectory(fuzz)
endif()

cmake_minimum_required(VERSION 3.22)
project(rubble VERSION 0.1.0 LANGUAGES C CXX)

# ---- options ---------------------------------------------------------------------------------
# MPI (docs/parallel.md): AUTO = on where an MPI (Open MPI) is found, ON = required, OFF = one rank only.
set(RUBBLE_ENABLE_MPI AUTO CACHE STRING "Build with MPI: AUTO, ON or OFF")
set_property(CACHE RUBBLE_ENABLE_MPI PROPERTY STRINGS AUTO ON OFF)
option(RUBBLE_ENABLE_TESTS "Build the GoogleTest suite" ON)
option(RUBBLE_ENABLE_PERF "Build the Google Benchmark suite in perf/" ON)
option(RUBBLE_WARNINGS_AS_ERRORS "Treat warnings in rubble's own code as errors" ON)
# The backend is the Kokkos installation found (Kokkos_ROOT): OpenMP+Serial here, CUDA or HIP in
# production. RUBBLE_BACKENDS lists the execution spaces the tests run on; default: all enabled.
set(RUBBLE_BACKENDS "" CACHE STRING "Execution spaces to test (Serial;OpenMP;Cuda;HIP); empty = all enabled")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# ---- dependencies ----------------------------------------------------------------------------
find_package(Kokkos 3.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus 3 REQUIRED)
# Host code generation (not for nvcc builds):
#  -fno-math-errno: no code reads errno after a math call, and the errno branch of sqrt keeps GCC
#    from vectorising the gravity loops. Values are unchanged (IEEE sqrt either way).
#  -ffp-contract=off: no fused multiply-adds, so vectorised and scalar code give the same bits.
#  -fno-trapping-math: no code traps floating-point exceptions, and without it GCC will not turn the
#    contact law's selects into branch-free code (a division it may not speculate). Values unchanged.
#  RUBBLE_NATIVE (default ON): the tree walk (tree/CMakeLists.txt), the contact kernels
#    (contact/CMakeLists.txt) and the leapfrog's passes (core/app/run/CMakeLists.txt) are compiled
#    with -march=native, the vector units of the build machine: the walk 2.5x faster here, the
#    contact law in batches of 16 lanes (AVX2 or wider), the integration pass 2.4x (AVX-512;
#    docs/performance.md). The same bits either way. OFF for a binary that must run on other CPUs.
option(RUBBLE_NATIVE "Compile the tree walk, the contact kernels and the leapfrog's passes for this machine's CPU (-march=native)" ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT Kokkos_ENABLE_CUDA)
  add_compile_options(-fno-math-errno -ffp-contract=off -fno-trapping-math)
endif()
find_package(CLI11 2 REQUIRED)
find_path(VORO_INCLUDE_DIR voro++/voro++.hh REQUIRED)
find_library(VORO_LIBRARY voro++ REQUIRED)
if(RUBBLE_ENABLE_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
  set(RUBBLE_WITH_MPI ${MPI_CXX_FOUND})
elseif(RUBBLE_ENABLE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  set(RUBBLE_WITH_MPI ON)
else()
  set(RUBBLE_WITH_MPI OFF)
endif()
message(STATUS "rubble: MPI ${RUBBLE_WITH_MPI} (RUBBLE_ENABLE_MPI=${RUBBLE_ENABLE_MPI})")

include(RubbleBackends)   # RUBBLE_TEST_BACKENDS from the Kokkos build
include(RubbleWarnings)   # rubble_project_warnings(target)
include(RubbleNative)     # rubble_native_sources(file ...): -march=native under RUBBLE_NATIVE

# ---- version header --------------------------------------------------------------------------
# Written at configure time and refreshed by every build (cmake/WriteVersion.cmake), so outputs name
# the commit the binary was built from.
set(RUBBLE_VERSION_ARGS -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DINPUT=${PROJECT_SOURCE_DIR}/core/Version.hpp.in
    -DOUTPUT=${PROJECT_BINARY_DIR}/generated/rubble/Version.hpp -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${RUBBLE_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake)
add_custom_target(rubble_version ALL
                  COMMAND ${CMAKE_COMMAND} ${RUBBLE_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
                  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/rubble/Version.hpp
                  COMMENT "Version header (git describe)" VERBATIM)

# ---- libraries: one per folder; the arrows below are the only allowed dependencies ------------
# Ground floor: core. Middle floor, siblings on core: kernels, tree, contact, analysis. Top floors,
# the application wing core/app: run (the run driver) <- pile (the builder) <- study <- cli (bin/rubble).
# docs/layering.md draws it; tests/check-layering.py (ctest layering) checks every #include.
add_subdirectory(core)       # rubble_core: state, config, units, HDF5/XDMF I/O, checkpoints
add_subdirectory(kernels)    # rubble_kernels -> core: integrators, reductions
add_subdirectory(tree)       # rubble_tree -> core: self-gravity (octree, direct sum)
add_subdirectory(contact)    # rubble_contact -> core: contact detection and force models
add_subdirectory(analysis)   # rubble_analysis -> core: shape models, Voronoi, stresses, fits (Eigen, Voro++)
add_subdirectory(core/app)   # rubble_run, rubble_pile, rubble_study, bin/rubble

# ---- install: cmake --install build --prefix PREFIX ---------------------------------------------
#   PREFIX/bin/rubble, PREFIX/bin/rubble-plot-*  (the plot scripts; they find a Python with h5py)
#   PREFIX/share/rubble/configs/                  (configs/ and configs/studies/)
#   PREFIX/share/rubble/shapes/                   (the radar shape models of ../shared/data/shapes, when present)
#   PREFIX/share/doc/rubble/                      (README, docs/)
include(GNUInstallDirs)
install(TARGETS rubble RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rubble/configs)
install(FILES scripts/rubble_python.py DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(script plot-diagnostics plot-spinup plot-study plot-slopes plot-theory plot-failure plot-ladder limits-vs-stiffness rve-resolution
               stiffness-extrapolate)
  install(PROGRAMS scripts/${script}.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME rubble-${script})
endforeach()
if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/data/shapes)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/../shared/data/shapes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rubble/shapes)
endif()
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(RUBBLE_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RUBBLE_ENABLE_PERF)
  add_subdirectory(perf)
endif()

# rubble_core: the ground floor (state, config, units, I/O). Includes nothing else of rubble's.
#
# The configuration parser is its own host-only target (no Kokkos, so never compiled by nvcc:
# toml++ does not get through nvcc's front end).
add_library(rubble_config Config.cpp ConfigText.cpp ConfigSchema.cpp TomlPrescan.cpp)
target_include_directories(rubble_config PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rubble_config PRIVATE tomlplusplus::tomlplusplus)
rubble_project_warnings(rubble_config)
if(Kokkos_ENABLE_CUDA)
  target_compile_options(rubble_config PRIVATE --host-only) # nvcc_wrapper: run the host compiler only
endif()

add_library(rubble_core
  Comm.cpp
  CpuBudget.cpp
  FolderLock.cpp
  Hdf5File.cpp
  PhaseTimers.cpp
  Progress.cpp
  Snapshot.cpp
  StopSignals.cpp
  TimeSeries.cpp)
target_include_directories(rubble_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_include_directories(rubble_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
add_dependencies(rubble_core rubble_version) # Snapshot.cpp, TimeSeries.cpp include the version header
target_link_libraries(rubble_core PUBLIC rubble_config Kokkos::kokkos ${HDF5_C_LIBRARIES})
if(RUBBLE_WITH_MPI)
  target_link_libraries(rubble_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(rubble_core PUBLIC RUBBLE_HAVE_MPI=1)
endif()
rubble_project_warnings(rubble_core)

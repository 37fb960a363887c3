# rubble_native_sources(file ...): compile these sources of the calling directory with -march=native
# under RUBBLE_NATIVE (host GCC/Clang builds; not for nvcc), the vector units of the build machine:
# the kernels written for vector lanes (the top-level CMakeLists.txt says which and why).
function(rubble_native_sources)
  if(RUBBLE_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT Kokkos_ENABLE_CUDA)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS -march=native)
  endif()
endfunction()

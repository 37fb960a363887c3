# Warnings for rubble's own targets (never for dependencies); errors when RUBBLE_WARNINGS_AS_ERRORS.
function(rubble_project_warnings target)
  get_target_property(_type ${target} TYPE)
  set(_scope PRIVATE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  if(Kokkos_ENABLE_CUDA)
    # nvcc_wrapper forwards host flags with -Xcompiler; keep the set small there.
    # 20012: "__host__ __device__ annotation ignored on a defaulted function" (Eigen's headers).
    # 20011/20014: a host function called from device code: an error, never a warning.
    target_compile_options(${target} ${_scope} -Wall
                           "SHELL:-Xcudafe --diag_suppress=20012,--diag_error=20011,--diag_error=20014")
  else()
    target_compile_options(${target} ${_scope} -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  endif()
  if(RUBBLE_WARNINGS_AS_ERRORS)
    target_compile_options(${target} ${_scope} -Werror)
  endif()
endfunction()

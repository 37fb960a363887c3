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
    target_compile_options(${target} ${_scope} -Wall
                           $<$<COMPILE_LANGUAGE:CXX>:SHELL:-Xcudafe --diag_suppress=20012>)
  else()
    target_compile_options(${target} ${_scope} -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  endif()
  if(RUBBLE_WARNINGS_AS_ERRORS)
    target_compile_options(${target} ${_scope} -Werror)
  endif()
endfunction()

# rubble_kernels -> core: integrators and reductions (header templates, instantiated by their users).
add_library(rubble_kernels INTERFACE)
target_link_libraries(rubble_kernels INTERFACE rubble_core)

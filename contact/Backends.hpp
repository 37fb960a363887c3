#pragma once
// Explicit instantiation of a class template for every Kokkos execution space this build enables
// (the contact rooms are compiled once, in their own .cpp, for each backend).
#include <Kokkos_Core.hpp>

#if defined( KOKKOS_ENABLE_SERIAL )
#define RUBBLE_INSTANTIATE_SERIAL( T ) template struct T<Kokkos::Serial>;
#else
#define RUBBLE_INSTANTIATE_SERIAL( T )
#endif
#if defined( KOKKOS_ENABLE_OPENMP )
#define RUBBLE_INSTANTIATE_OPENMP( T ) template struct T<Kokkos::OpenMP>;
#else
#define RUBBLE_INSTANTIATE_OPENMP( T )
#endif
#if defined( KOKKOS_ENABLE_CUDA )
#define RUBBLE_INSTANTIATE_CUDA( T ) template struct T<Kokkos::Cuda>;
#else
#define RUBBLE_INSTANTIATE_CUDA( T )
#endif
#if defined( KOKKOS_ENABLE_HIP )
#define RUBBLE_INSTANTIATE_HIP( T ) template struct T<Kokkos::Experimental::HIP>;
#else
#define RUBBLE_INSTANTIATE_HIP( T )
#endif
// Instantiates the struct template T for every enabled backend.
#define RUBBLE_INSTANTIATE_FOR_BACKENDS( T )                                                                           \
    RUBBLE_INSTANTIATE_SERIAL( T )                                                                                     \
    RUBBLE_INSTANTIATE_OPENMP( T ) RUBBLE_INSTANTIATE_CUDA( T ) RUBBLE_INSTANTIATE_HIP( T )

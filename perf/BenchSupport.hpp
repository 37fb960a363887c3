#pragma once
// Shared by the benchmarks: sizes (full or --tiny), test data and the rate counters.
#include "core/ParticleState.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace rubble::bench
{
using Exec = Kokkos::DefaultExecutionSpace;
using Mem = Exec::memory_space;

bool tiny(); // --tiny: smallest sizes only (the ctest smoke run)

// Sizes: the full list, or its first entry divided down when tiny.
std::vector<std::int64_t> sizes( std::vector<std::int64_t> full, std::int64_t tiny_size );

// A random cloud of n spheres in a ball of radius big_r (positions, radii, masses; ids 0..n-1).
HostState randomCloud( Index n, double big_r, std::uint64_t seed );

// Sets counters: rate (items/s over the manual time), and bytes per particle when given.
void setRate( benchmark::State& state, double items_per_iteration, const char* what );

// Bytes of every per-particle field of one particle (the state's footprint).
std::size_t bytesPerParticle();
} // namespace rubble::bench

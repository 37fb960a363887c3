#pragma once
// The execution space a test binary runs on: RUBBLE_TEST_EXECSPACE is set per binary by
// rubble_add_test (Kokkos::Serial, Kokkos::OpenMP, Kokkos::Cuda, ...).
#include <Kokkos_Core.hpp>

#include <string>
#include <unistd.h>

namespace rubble::test
{
using ExecSpace = RUBBLE_TEST_EXECSPACE;
using MemSpace = ExecSpace::memory_space;

// A fresh scratch directory for a test, under the build tree.
inline std::string scratchDir( const std::string& name )
{
    const std::string dir = std::string( RUBBLE_BINARY_DIR ) + "/test-scratch/" + name + "_" + ExecSpace::name() + "_" +
                            std::to_string( getpid() );
    const std::string cmd = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
    if ( std::system( cmd.c_str() ) != 0 )
        throw std::runtime_error( "cannot create " + dir );
    return dir;
}
} // namespace rubble::test

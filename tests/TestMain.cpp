// GoogleTest main shared by every test binary: initialises Kokkos (threads from --kokkos-threads)
// and installs rubble's configuration schema, as the command line does.
#include "core/app/pile/RubbleConfigSchema.hpp"

#include <Kokkos_Core.hpp>
#include <gtest/gtest.h>

int main( int argc, char* argv[] )
{
    Kokkos::ScopeGuard kokkos( argc, argv );
    rubble::installRubbleConfigSchema();
    ::testing::InitGoogleTest( &argc, argv );
    return RUN_ALL_TESTS();
}

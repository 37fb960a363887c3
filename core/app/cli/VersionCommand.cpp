// `rubble version`: the version, the commit it was built from and the Kokkos configuration.
#include "Subcommand.hpp"

#include <rubble/Version.hpp>

#include <Kokkos_Core.hpp>

#include <iostream>

namespace rubble
{
Subcommand addVersionCommand( CLI::App& app )
{
    auto* version = app.add_subcommand( "version", "Version, build and Kokkos configuration" );
    return { version, true,
             []
             {
                 std::cout << "rubble " << kVersion << " (" << kGitDescribe << ")\n";
                 Kokkos::print_configuration( std::cout, false );
                 return 0;
             } };
}
} // namespace rubble

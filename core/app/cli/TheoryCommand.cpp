// `rubble theory`: the continuum spin limits kappa(phi) of a cohesionless sphere (docs/theory.md).
#include "Subcommand.hpp"

#include "analysis/ContinuumTheory.hpp"
#include "core/Hdf5File.hpp"
#include "core/Units.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

namespace rubble
{
namespace
{
struct TheoryCommandOptions
{
    double phi_min_deg = 5, phi_max_deg = 60, phi_step_deg = 5, nu = 0.25;
    std::string csv;
};

int theoryCommand( const TheoryCommandOptions& o )
{
    std::string csv = "phi_deg,kappa_upper,kappa_lower\n";
    std::cout << "phi (deg)  kappa_upper (Drucker-Prager, volume average)  kappa_lower (elastic centre, nu = " << o.nu
              << ")\n";
    for ( double phi = o.phi_min_deg; phi <= o.phi_max_deg + 1e-9; phi += o.phi_step_deg )
    {
        const double rad = phi * units::pi / 180.0;
        const double up = kappaUpperDruckerPrager( rad ), lo = kappaLowerCentreYield( rad, o.nu );
        char row[160];
        std::snprintf( row, sizeof row, "%9.2f  %10.6f  %10.6f\n", phi, up, lo );
        std::cout << row;
        std::snprintf( row, sizeof row, "%.6g,%.10g,%.10g\n", phi, up, lo );
        csv += row;
    }
    if ( !o.csv.empty() )
    {
        writeTextFileAtomic( o.csv, csv );
        std::cout << "written " << o.csv << "\n";
    }
    return 0;
}
} // namespace

Subcommand addTheoryCommand( CLI::App& app )
{
    auto o = std::make_shared<TheoryCommandOptions>();
    auto* theory = app.add_subcommand(
        "theory", "Continuum spin limits kappa(phi) of a cohesionless sphere: Drucker-Prager upper and lower limits" );
    theory->add_option( "--phi-min", o->phi_min_deg, "Smallest friction angle, deg" )->capture_default_str();
    theory->add_option( "--phi-max", o->phi_max_deg, "Largest friction angle, deg" )->capture_default_str();
    theory->add_option( "--phi-step", o->phi_step_deg, "Step, deg" )
        ->check( CLI::PositiveNumber )
        ->capture_default_str();
    theory->add_option( "--nu", o->nu, "Poisson's ratio of the elastic lower limit" )
        ->check( CLI::Range( 0.0, 0.4999 ) )
        ->capture_default_str();
    theory->add_option( "--csv", o->csv, "Also write the table as CSV (scripts/plot-theory.py plots it)" );
    return { theory, false, [o] { return theoryCommand( *o ); } };
}
} // namespace rubble

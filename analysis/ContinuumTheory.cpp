#include "ContinuumTheory.hpp"

#include "core/Units.hpp"

#include <cmath>

namespace rubble
{
double druckerPragerSlope( double phi )
{
    return 2.0 * std::sin( phi ) / ( std::sqrt( 3.0 ) * ( 3.0 - std::sin( phi ) ) );
}

double kappaUpperDruckerPrager( double phi )
{
    const double s = std::sin( phi );
    return std::sqrt( 2.0 * s / ( 1.0 + s ) );
}

std::array<double, 3> volumeAveragedStress( double rho, double a, double w )
{
    const double g = 2.0 * units::pi * units::G * rho * rho * ( 2.0 / 3.0 );
    return { ( rho * w * w - g ) * a * a / 5.0, ( rho * w * w - g ) * a * a / 5.0, -g * a * a / 5.0 };
}
} // namespace rubble

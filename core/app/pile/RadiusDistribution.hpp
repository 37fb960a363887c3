#pragma once
// Particle radii: monodisperse, or the differential power law dN/dr ~ r^q on [r_min, r_max]
// (the paper's polydisperse models: q = -3; SPEC "Rubble piles"), sampled by inverting the CDF
//   F(r) = (r^(q+1) - r_min^(q+1)) / (r_max^(q+1) - r_min^(q+1))   (q != -1; logarithmic at q = -1).
#include "core/Random.hpp"

namespace rubble
{
struct RadiusDistribution
{
    double r_min = 10.0, r_max = 10.0; // m; equal = monodisperse
    double exponent = -3.0;            // q of dN/dr ~ r^q

    bool monodisperse() const { return r_max <= r_min; }
    double sample( Random& rng ) const;
    double cdf( double r ) const;
    double mean( int power ) const; // <r^power> over the distribution
    RadiusDistribution scaled( double s ) const { return { s * r_min, s * r_max, exponent }; }
};
} // namespace rubble

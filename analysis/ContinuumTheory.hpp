#pragma once
// Continuum spin limits of a cohesionless sphere as functions of the friction angle phi (SPEC
// "Continuum theory"; the paper's Fig. 23), in kappa = Omega / sqrt(4 pi G rho / 3).
//
// Upper limit (Holsapple 2007): the volume-averaged stresses of a uniform spinning sphere,
//   sigma_i = (rho w^2 delta_i - 2 pi G rho^2 A_i) a^2 / 5, A_i = 2/3, delta = (1, 1, 0),
// at the Drucker-Prager limit sqrt(J2) = -s I1 with s = 2 sin(phi) / (sqrt(3) (3 - sin(phi))):
//   kappa^2 = 3 s / (1/sqrt(3) + 2 s) = 2 sin(phi) / (1 + sin(phi)).
#include <array>

namespace rubble
{
double kappaUpperDruckerPrager( double phi_rad );

// The volume-averaged principal stresses (Pa) of a uniform sphere of radius a spinning at w about z.
std::array<double, 3> volumeAveragedStress( double rho, double a, double w );

// The Drucker-Prager slope s(phi) of the circumscribing cone.
double druckerPragerSlope( double phi_rad );
} // namespace rubble

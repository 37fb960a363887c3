#pragma once
// Study-level analysis of spin-up runs (SPEC "Critical spin limits"; paper Secs. 3.3.3, 4.2):
//  - the creep test on the hold phase of a run held at T_final: does the body still creep?
//  - the kappa fit of critical spin rates over bulk densities, Omega_c = kappa sqrt(4 pi G rho/3)
//    (Eq. 22), and the critical bulk density at a given period.
#include <string>
#include <vector>

namespace rubble
{
// One quantity's trend over the hold, from block means (robust to oscillations faster than a block,
// like theta_max's): the series is cut into `blocks` equal-time blocks; the least-squares slope of
// the block means against time, its standard error from the residuals (blocks - 2 degrees of
// freedom), t = slope / se, and the change over the analysed interval (slope x duration).
struct Trend
{
    double slope = 0, stderr_slope = 0, t = 0, change = 0;
    bool significant = false; // |t| above the two-sided 1% critical value and |change| above the floor
};

// The single fall (a downward step) that, with a straight line, fits a series best (least squares
// over every split between two samples; splits whose best step is a rise are skipped): its size, its time (midway
// between the two samples, from the start of the series), and the block trend of the series with the step taken out
// (the samples after it shifted back by it).
struct StepFit
{
    double step = 0, at_s = 0;
    Trend without;
};

struct CreepVerdict
{
    Trend theta_max, eta_b, coordination;
    StepFit coordination_event;          // fitted when the coordination number falls significantly
    bool coordination_one_event = false; // ... and without that step it does not: not counted as creep
    StepFit eta_event;                   // the same for eta_B (with CreepTestOptions::eta_events)
    bool eta_one_event = false;
    bool creeping = false; // a significant trend in a failure direction (theta up, eta_B or CN down)
    std::string reason;    // which quantity, with its change and t
};

struct CreepTestOptions
{
    int blocks = 8;
    double skip_fraction = 1.0 / 3.0; // the first third of the hold is the response to the last spin-up
    double theta_floor_deg = 0.5;     // smallest change over the interval that counts as creep
    double eta_floor = 2e-4;          // (a fifth of T_c2's 1e-3)
    double coordination_floor = 0.02;
    bool coordination_events = true; // a CN fall carried by one event (see creepTest) is not creep
    // ... and an eta_B fall carried by one event (plain Voronoi cells of a mixture step when one
    // boulder's neighbourhood changes: docs/physics.md, "Packing of a mixture"). Off: the studies'
    // verdicts count every eta_B fall (docs/studies.md, "The T_c3 search").
    bool eta_events = false;
};

// The verdict's three trends as CSV fields, the change over the analysed part and its t for
// theta_max (deg), eta_B and the coordination number, so that a stable hold shows how far below its
// floors it was (creepTrendsCsvHeader: the column names, without a leading comma).
std::string creepTrendsCsvHeader();
std::string creepTrendsCsv( const CreepVerdict& v );
// The same as one line of text, each with its floor: "theta_max +0.12 deg (t 1.3; floor 0.5), ...".
std::string creepTrendsText( const CreepVerdict& v, const CreepTestOptions& o = CreepTestOptions() );

Trend blockTrend( const std::vector<double>& t, const std::vector<double>& y, int blocks, double floor );
StepFit bestFall( const std::vector<double>& t, const std::vector<double>& y, int blocks, double floor );

// t: times of the hold-phase rows (from the start of the hold); NaN entries are skipped.
CreepVerdict creepTest( const std::vector<double>& t, const std::vector<double>& theta_max_deg,
                        const std::vector<double>& eta_b, const std::vector<double>& coordination,
                        const CreepTestOptions& o = CreepTestOptions() );

// Surface lift-off during a hold: the time (from the first row) of the first row at which the sphere
// farthest from the centre of mass lies more than `fraction` beyond its distance at the first row, or
// NaN. A sphere leaving the surface shows here long before eta_B or the coordination number move
// beyond their floors (docs/results/ladder-hcp-rcp: HCP-10k's holds next to T_c3).
constexpr double kLiftOffFraction = 0.05;
double liftOffTime( const std::vector<double>& t, const std::vector<double>& farthest_m,
                    double fraction = kLiftOffFraction );

struct KappaFit
{
    double kappa = 0, stderr_kappa = 0;
    double critical_density = 0; // kg/m^3 at which the critical period is `period_h`
    double period_h = 2.26;
};

// Least squares through the origin of omega_c (rad/s) against sqrt(4 pi G rho / 3).
KappaFit fitKappa( const std::vector<double>& rho, const std::vector<double>& omega_c, double period_h = 2.26 );
} // namespace rubble

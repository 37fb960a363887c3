// Issue 13 (label `long`): a settled random rubble pile spun far below failure must not creep by
// itself. The pile (RCP, ~1000 spheres of the embedded Didymos-like shape, built frictionless and
// settled) is held at T = 5 h (kappa ~ 0.46, theta_max ~ 9 deg) for five rotations; the hold's
// creep test must say stable, as for the same pile barely spinning (T = 1000 h). With the springs
// only projected onto the new tangent plane (contact.spring_frame = "normal", the update before
// the fix) the same hold drifts: the coordination number falls as the stuck springs, fixed in
// space, are dragged round by the turning grains and slip. That case shows the test can fail.
#include "core/app/pile/PileBuilder.hpp"
#include "core/app/run/RunDriver.hpp"
#include "core/app/run/SpinLimits.hpp"

#include "SpinRig.hpp"
#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace rubble;

namespace
{
std::string randomPile()
{
    const std::string dir = test::freshDir( "hold_pile" );
    Config c;
    c.set( "build.packing=random" );
    c.set( "build.radius_min_m=10" );
    c.set( "build.radius_max_m=10" );
    c.set( "build.target_particles=1000" );
    c.set( "build.work_dir=" + dir + "/work" );
    c.set( "build.output=" + dir + "/pile.h5" );
    return buildPile( c, true ).output;
}

// Settles 4000 s at period_h, then holds there for five rotations; returns the creep test.
HoldCreep hold( const std::string& pile, double period_h, const std::string& frame, const std::string& name )
{
    const std::string dir = test::freshDir( "hold_" + name );
    const double settle = 4000.0, length = 5.0 * 3600.0 * std::min( period_h, 5.0 );
    Config c = test::spinRun( dir, pile ); // (SpinRig.hpp) with tree gravity and a coarser sampling
    c.set( "gravity.method=tree" );
    c.set( "gravity.refresh_steps=5" );
    c.set( "contact.spring_frame=" + frame );
    c.set( "spin.period_start_h=" + std::to_string( period_h ) );
    c.set( "spin.time_start_s=" + std::to_string( settle ) );
    c.set( "spin.hold_from_s=" + std::to_string( settle ) );
    c.set( "run.t_end_s=" + std::to_string( settle + length ) );
    c.set( "output.diagnostics_interval_s=300" );
    c.set( "analysis.interval_s=600" );
    RunOptions o;
    o.quiet = true;
    runSimulation( c, o );
    const HoldCreep h = holdCreepTest( dir + "/diagnostics.h5", settle );
    const CreepVerdict& v = h.verdict;
    std::printf( "%-22s CN change %+.4f (t %+.1f), eta_B %+.2e (t %+.1f), theta_max %+.2f deg (t %+.1f): %s\n",
                 name.c_str(), v.coordination.change, v.coordination.t, v.eta_b.change, v.eta_b.t, v.theta_max.change,
                 v.theta_max.t, v.creeping ? v.reason.c_str() : "stable" );
    return h;
}
} // namespace

TEST( SpinHold, ASettledRandomPileHeldFarBelowFailureDoesNotCreep )
{
    const std::string pile = randomPile();
    const HoldCreep still = hold( pile, 1000.0, "pair", "still_1000h" );
    const HoldCreep spun = hold( pile, 5.0, "pair", "spun_5h" );
    const HoldCreep legacy = hold( pile, 5.0, "normal", "spun_5h_normal_frame" );
    // Measured (1000 spheres; ~150 s at 2 threads, 240 s at 1, same numbers): still and spun both show |change of CN| <
    // 1e-4 and |change of eta_B| < 1e-7 over the analysed hold; the "normal" update drifts (CN -0.012, eta_B +4.9e-4
    // with t = 10; the 1868-sphere pile of configs/build-rcp-small.toml loses 0.10 in CN over 40,000 s and is judged
    // creeping, docs/spinup.md).
    for ( const HoldCreep* h : { &still, &spun } )
    {
        EXPECT_FALSE( h->disrupted );
        EXPECT_FALSE( h->verdict.creeping ) << h->verdict.reason;
        EXPECT_LT( std::abs( h->verdict.coordination.change ), 0.002 );
        EXPECT_LT( std::abs( h->verdict.eta_b.change ), 2e-5 );
        // theta_max is the largest angle of a few RVEs and wanders in a still pile: -0.20 deg (t =
        // -1.8) over the still hold on 2026-12-23, so it is held to the creep test's floor.
        EXPECT_LT( std::abs( h->verdict.theta_max.change ), CreepTestOptions().theta_floor_deg );
    }
    EXPECT_TRUE( std::abs( legacy.verdict.coordination.change ) > 0.005 ||
                 std::abs( legacy.verdict.eta_b.change ) > 2e-4 )
        << "the old spring update no longer drifts: the test lost its teeth";
}

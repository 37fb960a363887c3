#pragma once
// The neighbour list's rebuild test for spheres that left the pile: a clearance per flyer.
//
// The list holds every pair within r_i + r_j + skin at the build (NeighbourList.cpp), so a pair it
// lacks had a gap g_ij = |x0_i - x0_j| - r_i - r_j >= skin there, and can touch only after its two
// spheres moved, other than with the pile's rigid motion, by d_i + d_j >= g_ij (the residuals of
// RigidMotionFit.hpp). The two-largest test bounds every g_ij by the skin: past T_c1 a dozen shed
// spheres flying at 0.1-0.4 m/s, each tens of metres from anything, rebuild the list every ~19
// steps (docs/performance.md, "Holds past T_c1").
//
// At a build, the spheres that moved most over the list's last life (at least a quarter skin; at
// most kMaxFlyers of them) become the flyers F, and their gaps at the build are measured exactly:
//   c_f    = min g_fj over the non-flyers j the list lacks (an O(N) search per flyer),
//   g_ff'  = the gap of two flyers the list lacks (a listed pair needs no bound).
// Then at a test, a flyer f is cleared while
//   d_f + max_{j not in F} d_j < c_f   and   d_f + d_f' < g_ff' for each such flyer pair,
// for then no pair of f's the list lacks can touch. The rest (the non-flyers and the flyers not
// cleared) keep the two-largest test: the list holds while the sum of their two largest d < skin.
// A pile without flyers therefore rebuilds exactly as before; which spheres are flyers only
// decides how long the list lasts, never whether it is complete (tests: test_contact_detection).
//
// One rank's particles, all present (no ghosts: a halo lacks the far particles a clearance needs;
// replicated ranks hold them all and decide alike). Maxima and minima only: the same decision for
// any thread count.
#include "RigidMotionFit.hpp"

#include "core/ParticleState.hpp"

#include <cstdint>
#include <vector>

namespace rubble
{
template <class ExecSpace>
struct FlyerClearance
{
    using MemSpace = typename ExecSpace::memory_space;
    using Vec3View = Kokkos::View<double* [3], MemSpace>;
    using ScalarView = Kokkos::View<double*, MemSpace>;
    static constexpr Index kMaxFlyers = 64;

    // At a build, before the list's build positions x0 are replaced by x: the flyers are the
    // particles whose residual from x0 to x under motion is at least skin / 4 (the largest ones
    // where more than kMaxFlyers are), and their gaps are measured at x.
    void choose( const ExecSpace& space, const Vec3View& x0, const Vec3View& x, const ScalarView& r, Index n,
                 const RigidMotion& motion, double skin );
    // No flyers (a build with no motion since the last to choose them by).
    void clear() { _count = 0; }
    Index count() const { return _count; }

    // Whether no pair the list (built at x0 with this skin) lacks can touch at x: the rule above.
    // Only after choose() on the same build, with the motion fitted from x0 to x.
    bool listHolds( const ExecSpace& space, const Vec3View& x0, const Vec3View& x, Index n, const RigidMotion& motion,
                    double skin );

    Kokkos::View<std::uint8_t*, MemSpace> _is_flyer; // per particle, 1 for a flyer
    Kokkos::View<Index*, MemSpace> _flyers;          // kMaxFlyers slots, _count used
    ScalarView _clearance;                           // c_f (the largest double: no non-flyer the list lacks)
    std::vector<double> _clearance_host;             // the same, on the host for the tests
    ScalarView _residual;                            // d_f at the last test (scratch)
    std::vector<double> _pair_gap;                   // g_ff', count x count (+inf: listed, or f = f')
    Index _count = 0;
};
} // namespace rubble

#pragma once
// The neighbour list's displacement test with the pile's rigid motion factored out.
//
// A list built at positions x0 holds every pair within r_i + r_j + skin; it stays complete while
// no pair has approached by the skin. Distances do not change under a rigid motion, so for any
// rotation R and points c0, c the mapped positions y_i = R^T (x_i - c) + c0 have the same pair
// distances as x_i, and two particles i != j have approached by at most |y_i - x0_i| + |y_j - x0_j|,
// so by at most the sum of the two largest of these (not twice the largest: one sphere that
// lifted off and flies past the skin while the pile holds still keeps the list twice as long). With R = I
// that is the plain displacement test; with the best-fit rotation of the particles since the build
// (Kabsch: the polar factor of sum (x0_i - c0)(x_i - c)^T, c0 and c the centroids) a pile spinning
// as a body no longer rebuilds every few steps because its surface sweeps through the skin
// (at T = 2.3 h a 400-m pile's equator moves 0.3 m per second). Both bounds are safe, whatever R
// is; the fit only decides how long the list lasts. Walls do not turn with the pile: a solver with
// walls uses the plain test only (ContactSolver::needsRebuild).
//
// The sums are taken in blocks of kBlock particles, each block in index order, and the blocks are
// added in order on the host: the fit, and so the rebuild steps, are the same bits for any thread
// count (docs/physics.md, "Determinism").
#include "core/ParticleState.hpp"

#include <cmath>
#include <cstdint>

namespace rubble
{
// The two largest of a set of values >= 0 (a reduction value: join by +=; first >= second).
struct TwoLargest
{
    double first = 0.0, second = 0.0;
    KOKKOS_INLINE_FUNCTION TwoLargest() = default;
    KOKKOS_INLINE_FUNCTION static void insert( double& first, double& second, double v )
    {
        if ( v > first )
        {
            second = first;
            first = v;
        }
        else if ( v > second )
            second = v;
    }
    KOKKOS_INLINE_FUNCTION void add( double v ) { insert( first, second, v ); }
    // The square roots (the reductions take squared distances).
    TwoLargest roots() const
    {
        TwoLargest d;
        d.first = std::sqrt( first );
        d.second = std::sqrt( second );
        return d;
    }
    KOKKOS_INLINE_FUNCTION TwoLargest& operator+=( const TwoLargest& o )
    {
        add( o.first );
        add( o.second );
        return *this;
    }
    KOKKOS_INLINE_FUNCTION void operator+=( const volatile TwoLargest& o ) volatile
    {
        double a = first, b = second;
        insert( a, b, o.first );
        insert( a, b, o.second );
        first = a;
        second = b;
    }
};

// The two largest |x_i - x0_i| over i < n (the plain displacement test's bound).
template <class ExecSpace, class Vec3View>
TwoLargest largestDisplacements( const ExecSpace& space, const Vec3View& x0, const Vec3View& x, Index n )
{
    TwoLargest d2;
    Kokkos::parallel_reduce(
        "rubble::largestDisplacements", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i, TwoLargest& acc ) { acc.add( norm2( load3( x, i ) - load3( x0, i ) ) ); }, d2 );
    return d2.roots();
}

struct RigidMotion
{
    double R[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }; // x - c ~ R (x0 - c0)
    Vec3 c0, c;                                                 // centroids at the build and now
    bool valid = false; // false: too few particles or a degenerate (planar, collinear) set
};

// |R^T (x - c) - (x0 - c0)|^2: how far a particle moved other than with the body, squared (with the
// default motion, R = I and c = c0 = 0, its plain displacement).
KOKKOS_INLINE_FUNCTION double residual2( const RigidMotion& f, const Vec3& x, const Vec3& x0 )
{
    const Vec3 b = x - f.c;
    // R^T b: column k of R dotted with b.
    const Vec3 back( f.R[0][0] * b.x + f.R[1][0] * b.y + f.R[2][0] * b.z,
                     f.R[0][1] * b.x + f.R[1][1] * b.y + f.R[2][1] * b.z,
                     f.R[0][2] * b.x + f.R[1][2] * b.y + f.R[2][2] * b.z );
    return norm2( back - ( x0 - f.c0 ) );
}

// The first-moment and cross-moment sums of n particle pairs (x0_i, x_i), relative to the
// reference point o (which keeps the cancellation small): s0 = sum (x0 - o), s = sum (x - o),
// m = sum (x0 - o)(x - o)^T. Returns the best-fit rotation (RigidMotionFit.cpp).
RigidMotion rigidMotionFromSums( double n, const Vec3& o, const double s0[3], const double s[3], const double m[3][3] );

template <class ExecSpace>
struct RigidMotionFit
{
    using MemSpace = typename ExecSpace::memory_space;
    using Vec3View = Kokkos::View<double* [3], MemSpace>;
    static constexpr Index kBlock = 512;

    // The best-fit rigid motion taking x0(0..n-1) to x(0..n-1).
    RigidMotion fit( const ExecSpace& space, const Vec3View& x0, const Vec3View& x, Index n );

    // The two largest |R^T (x_i - c) - (x0_i - c0)|: how far particles moved other than with the body;
    // over the i with skip(i) == 0 where skip is not empty (FlyerClearance.hpp).
    static TwoLargest largestResiduals( const ExecSpace& space, const Vec3View& x0, const Vec3View& x, Index n,
                                        const RigidMotion& motion,
                                        const Kokkos::View<const std::uint8_t*, MemSpace>& skip = {} );
    // The largest of them.
    static double maxResidual( const ExecSpace& space, const Vec3View& x0, const Vec3View& x, Index n,
                               const RigidMotion& motion )
    {
        return largestResiduals( space, x0, x, n, motion ).first;
    }

    Kokkos::View<double* [18], MemSpace> _blocks; // per block: s0[3], s[3], m[9], and the reference point o
};
} // namespace rubble

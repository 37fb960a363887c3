#pragma once
// Global sums over the owned particles: mass, centre of mass, momentum, angular momentum (orbital
// about the origin plus spin I omega) and kinetic energy (translational and rotational).
// One pass, one reduction. The sum order depends on the thread count, so results agree between
// thread counts to round-off, not bitwise (same input and thread count -> same bits).
#include "core/ParticleState.hpp"

namespace rubble
{
// N sums in one reduction (a Kokkos reducer value: join by +=, also for volatile).
template <int N>
struct SumArray
{
    double v[N] = {};
    KOKKOS_INLINE_FUNCTION SumArray() = default;
    KOKKOS_INLINE_FUNCTION SumArray& operator+=( const SumArray& o )
    {
        for ( int k = 0; k < N; ++k )
            v[k] += o.v[k];
        return *this;
    }
    KOKKOS_INLINE_FUNCTION void operator+=( const volatile SumArray& o ) volatile
    {
        for ( int k = 0; k < N; ++k )
            v[k] += o.v[k];
    }
};

struct Moments
{
    double mass = 0;
    double mx[3] = { 0, 0, 0 }; // sum m x
    double p[3] = { 0, 0, 0 };  // linear momentum
    double l[3] = { 0, 0, 0 };  // angular momentum about the origin
    double ke_trans = 0, ke_rot = 0;

    KOKKOS_INLINE_FUNCTION Moments() = default;
    KOKKOS_INLINE_FUNCTION void add( const Moments& o )
    {
        mass += o.mass;
        ke_trans += o.ke_trans;
        ke_rot += o.ke_rot;
        for ( int d = 0; d < 3; ++d )
        {
            mx[d] += o.mx[d];
            p[d] += o.p[d];
            l[d] += o.l[d];
        }
    }
    KOKKOS_INLINE_FUNCTION Moments& operator+=( const Moments& o )
    {
        add( o );
        return *this;
    }
    KOKKOS_INLINE_FUNCTION void operator+=( const volatile Moments& o ) volatile
    {
        mass += o.mass;
        ke_trans += o.ke_trans;
        ke_rot += o.ke_rot;
        for ( int d = 0; d < 3; ++d )
        {
            mx[d] += o.mx[d];
            p[d] += o.p[d];
            l[d] += o.l[d];
        }
    }
    Vec3 centreOfMass() const { return Vec3( mx[0] / mass, mx[1] / mass, mx[2] / mass ); }
    Vec3 momentum() const { return Vec3( p[0], p[1], p[2] ); }
    Vec3 angularMomentum() const { return Vec3( l[0], l[1], l[2] ); }
    double kineticEnergy() const { return ke_trans + ke_rot; }
};

template <class ExecSpace, class MemSpace>
Moments computeMoments( const ExecSpace& space, const ParticleState<MemSpace>& s )
{
    auto x = s.x;
    auto v = s.v;
    auto w = s.omega;
    auto m = s.mass;
    auto inertia = s.inertia;
    Moments total;
    Kokkos::parallel_reduce(
        "rubble::Reductions::moments", Kokkos::RangePolicy<ExecSpace>( space, 0, s.numOwned() ),
        KOKKOS_LAMBDA( const Index i, Moments& acc ) {
            const Vec3 xi = load3( x, i ), vi = load3( v, i ), wi = load3( w, i );
            const Vec3 pi = m( i ) * vi;
            const Vec3 li = cross( xi, pi ) + inertia( i ) * wi;
            acc.mass += m( i );
            acc.ke_trans += 0.5 * m( i ) * norm2( vi );
            acc.ke_rot += 0.5 * inertia( i ) * norm2( wi );
            for ( int d = 0; d < 3; ++d )
            {
                acc.mx[d] += m( i ) * xi[d];
                acc.p[d] += pi[d];
                acc.l[d] += li[d];
            }
        },
        total );
    return total;
}

// Largest |x - c| over the owned particles, and whether any position, velocity or force is not finite.
struct StateHealth
{
    double max_distance = 0.0;
    int non_finite = 0; // number of particles with a NaN/inf field
};

template <class ExecSpace, class MemSpace>
StateHealth checkHealth( const ExecSpace& space, const ParticleState<MemSpace>& s, const Vec3& c )
{
    auto x = s.x;
    auto v = s.v;
    auto f = s.force;
    StateHealth h;
    Kokkos::parallel_reduce(
        "rubble::Reductions::health", Kokkos::RangePolicy<ExecSpace>( space, 0, s.numOwned() ),
        KOKKOS_LAMBDA( const Index i, double& dmax, int& bad ) {
            bool finite = true;
            for ( int d = 0; d < 3; ++d )
                finite = finite && Kokkos::Experimental::isfinite( x( i, d ) ) &&
                         Kokkos::Experimental::isfinite( v( i, d ) ) && Kokkos::Experimental::isfinite( f( i, d ) );
            if ( !finite )
                ++bad;
            const double r = norm( load3( x, i ) - c );
            if ( r > dmax )
                dmax = r;
        },
        Kokkos::Max<double>( h.max_distance ), h.non_finite );
    return h;
}
} // namespace rubble

#pragma once
// Rigid-body sums over a subset of particles (the main body of a spinning pile) and the rigid
// rotation correction the spin controller applies to it (SPEC "Spin-up path").
//
// Sums (one reduction): mass, sum m x, momentum, angular momentum about the origin (orbital plus
// spin I_i w_i), second moments sum m x x^T (xx, yy, zz, xy, xz, yz) and the spheres' own
// moments sum I_i. The host turns them into the centre of mass, the angular momentum and the
// inertia tensor about it (analysis/BodyFrame).
#include "Reductions.hpp"

#include "core/ParticleState.hpp"

namespace rubble
{
// v: m, mx[3], p[3], l[3], s[6], sum I_i
using BodySums = SumArray<17>;

// Particle i's terms of BodySums (the first 17 entries of acc).
template <int N>
KOKKOS_INLINE_FUNCTION void addBodyTerms( SumArray<N>& acc, double mi, const Vec3& xi, const Vec3& vi, const Vec3& wi,
                                          double inertia_i )
{
    static_assert( N >= 17, "BodySums has 17 entries" );
    const Vec3 pi = mi * vi;
    const Vec3 li = cross( xi, pi ) + inertia_i * wi;
    acc.v[0] += mi;
    for ( int d = 0; d < 3; ++d )
    {
        acc.v[1 + d] += mi * xi[d];
        acc.v[4 + d] += pi[d];
        acc.v[7 + d] += li[d];
    }
    acc.v[10] += mi * xi.x * xi.x;
    acc.v[11] += mi * xi.y * xi.y;
    acc.v[12] += mi * xi.z * xi.z;
    acc.v[13] += mi * xi.x * xi.y;
    acc.v[14] += mi * xi.x * xi.z;
    acc.v[15] += mi * xi.y * xi.z;
    acc.v[16] += inertia_i;
}

// Sums over the particles i < numOwned with member(i) != 0.
template <class ExecSpace, class MemSpace>
BodySums sumBody( const ExecSpace& space, const ParticleState<MemSpace>& s,
                  const Kokkos::View<const std::uint8_t*, MemSpace>& member )
{
    auto x = s.x;
    auto vel = s.v;
    auto w = s.omega;
    auto m = s.mass;
    auto inertia = s.inertia;
    BodySums total;
    Kokkos::parallel_reduce(
        "rubble::RigidBody::sums", Kokkos::RangePolicy<ExecSpace>( space, 0, s.numOwned() ),
        KOKKOS_LAMBDA( const Index i, BodySums& acc ) {
            if ( member( i ) )
                addBodyTerms( acc, m( i ), load3( x, i ), load3( vel, i ), load3( w, i ), inertia( i ) );
        },
        total );
    return total;
}

// updateMembership and then sumBody in one pass (one parallel region less per step): members
// farther than r_shed from c leave the body for good, the others are summed; `remaining` is how
// many stay. The same membership and the same bits as the two calls, for one thread count.
template <class ExecSpace, class MemSpace>
BodySums shedAndSumBody( const ExecSpace& space, const ParticleState<MemSpace>& s,
                         const Kokkos::View<std::uint8_t*, MemSpace>& member, const Vec3& c, double r_shed,
                         Index& remaining )
{
    auto x = s.x;
    auto vel = s.v;
    auto w = s.omega;
    auto m = s.mass;
    auto inertia = s.inertia;
    SumArray<18> total; // BodySums and the count of members
    Kokkos::parallel_reduce(
        "rubble::RigidBody::shed_and_sums", Kokkos::RangePolicy<ExecSpace>( space, 0, s.numOwned() ),
        KOKKOS_LAMBDA( const Index i, SumArray<18>& acc ) {
            if ( !member( i ) )
                return;
            const Vec3 xi = load3( x, i );
            if ( norm2( xi - c ) > r_shed * r_shed )
            {
                member( i ) = 0;
                return;
            }
            addBodyTerms( acc, m( i ), xi, load3( vel, i ), load3( w, i ), inertia( i ) );
            acc.v[17] += 1.0;
        },
        total );
    BodySums body;
    for ( int k = 0; k < 17; ++k )
        body.v[k] = total.v[k];
    remaining = static_cast<Index>( total.v[17] );
    return body;
}

// v_i += dw x (x_i - c), w_i += dw for the members: a rigid rotation about c added to the body
// (relative velocities at contacts unchanged, so no spurious friction).
template <class ExecSpace, class MemSpace>
void addRigidRotation( const ExecSpace& space, const ParticleState<MemSpace>& s,
                       const Kokkos::View<const std::uint8_t*, MemSpace>& member, const Vec3& c, const Vec3& dw )
{
    auto x = s.x;
    auto vel = s.v;
    auto w = s.omega;
    Kokkos::parallel_for(
        "rubble::RigidBody::add_rotation", Kokkos::RangePolicy<ExecSpace>( space, 0, s.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) {
            if ( !member( i ) )
                return;
            const Vec3 dv = cross( dw, load3( x, i ) - c );
            for ( int d = 0; d < 3; ++d )
            {
                vel( i, d ) += dv[d];
                w( i, d ) += dw[d];
            }
        } );
}

// Members farther than r_shed from c leave the body for good (member(i) = 0); returns how many
// members remain.
template <class ExecSpace, class MemSpace>
Index updateMembership( const ExecSpace& space, const ParticleState<MemSpace>& s,
                        const Kokkos::View<std::uint8_t*, MemSpace>& member, const Vec3& c, double r_shed )
{
    auto x = s.x;
    Index remaining = 0;
    Kokkos::parallel_reduce(
        "rubble::RigidBody::membership", Kokkos::RangePolicy<ExecSpace>( space, 0, s.numOwned() ),
        KOKKOS_LAMBDA( const Index i, Index& count ) {
            if ( member( i ) && norm2( load3( x, i ) - c ) > r_shed * r_shed )
                member( i ) = 0;
            count += member( i ) ? 1 : 0;
        },
        remaining );
    return remaining;
}
} // namespace rubble

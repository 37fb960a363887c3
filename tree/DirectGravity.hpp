#pragma once
// Self-gravity by direct summation over all pairs, O(N^2): the oracle for the octree and the
// method for small N. Each particle sums its sources in index order, so the result does not
// depend on the thread count (bitwise).
#include "GravityLaw.hpp"

#include "core/ParticleState.hpp"

namespace rubble
{
// Writes, for every owned particle i, the acceleration acc(i) and the potential phi(i) due to all
// other particles (owned and ghosts). acc and phi must hold at least numOwned() entries.
// Only the targets i in [first, last) (a rank's share; docs/parallel.md).
template <class ExecSpace, class MemSpace, class AccView, class PhiView>
void directGravityOf( const ExecSpace& space, const ParticleState<MemSpace>& p, const AccView& acc, const PhiView& phi,
                      Index first, Index last, const GravityLaw law = GravityLaw{} )
{
    auto x = p.x;
    auto m = p.mass;
    auto r = p.radius;
    const Index n_src = p.size();
    Kokkos::parallel_for(
        "rubble::DirectGravity::evaluate", Kokkos::RangePolicy<ExecSpace>( space, first, last ),
        KOKKOS_LAMBDA( const Index i ) {
            const Vec3 xi = load3( x, i );
            const double ri = r( i );
            Vec3 a;
            double ph = 0.0;
            for ( Index j = 0; j < n_src; ++j )
            {
                if ( j == i )
                    continue;
                const double s = ri < r( j ) ? ri : r( j );
                law.accumulate( load3( x, j ) - xi, m( j ), s, a, ph );
            }
            store3( acc, i, a );
            phi( i ) = ph;
        } );
}

template <class ExecSpace, class MemSpace, class AccView, class PhiView>
void directGravity( const ExecSpace& space, const ParticleState<MemSpace>& p, const AccView& acc, const PhiView& phi,
                    const GravityLaw law = GravityLaw{} )
{
    directGravityOf( space, p, acc, phi, 0, p.numOwned(), law );
}

// Adds m_i * acc(slot(i)) to the force of every owned particle: slot is the identity on one rank;
// a domain-decomposed rank's particles read the model's field, kept in the file order
// (core/app/run/RankDomain.hpp).
struct SameSlot
{
    KOKKOS_INLINE_FUNCTION Index operator()( const Index i ) const { return i; }
};
template <class ExecSpace, class MemSpace, class AccView, class SlotView = SameSlot>
void addGravityForce( const ExecSpace& space, const ParticleState<MemSpace>& p, const AccView& acc,
                      const SlotView& slot = SameSlot() )
{
    auto f = p.force;
    auto m = p.mass;
    Kokkos::parallel_for(
        "rubble::DirectGravity::addForce", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) {
            for ( int d = 0; d < 3; ++d )
                f( i, d ) += m( i ) * acc( slot( i ), d );
        } );
}

// Potential energy 0.5 sum_i m_i phi_i.
template <class ExecSpace, class MemSpace, class PhiView>
double potentialEnergy( const ExecSpace& space, const ParticleState<MemSpace>& p, const PhiView& phi )
{
    auto m = p.mass;
    double e = 0.0;
    Kokkos::parallel_reduce(
        "rubble::DirectGravity::potentialEnergy", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i, double& sum ) { sum += 0.5 * m( i ) * phi( i ); }, e );
    return e;
}
} // namespace rubble

#pragma once
// Particle state: a struct of Kokkos Views, one entry per sphere (SPEC "Particles").
//
// Layout: owned particles occupy [0, numOwned()), ghosts (copies of other ranks' particles, for the
// MPI halo) follow at [numOwned(), size()). Every per-particle field is listed exactly once, in
// forEachField(); resize, permute, sort and the snapshot/checkpoint I/O all go through it, so a new
// field can never be forgotten by one of them.
#include "Types.hpp"

#include <Kokkos_Core.hpp>
#include <Kokkos_Sort.hpp>

#include <stdexcept>
#include <string>
#include <type_traits>

namespace rubble
{
// out(i, ...) = in(perm(i), ...) for a rank-1 or rank-2 View (a functor: nvcc forbids device
// lambdas inside the generic lambdas that walk the field list).
template <class ViewType, class PermView>
struct PermuteCopy
{
    ViewType out, in;
    PermView perm;
    KOKKOS_INLINE_FUNCTION void operator()( const Index i ) const
    {
        if constexpr ( ViewType::rank == 1 )
            out( i ) = in( perm( i ) );
        else
            for ( Index d = 0; d < ViewType::static_extent( 1 ); ++d )
                out( i, d ) = in( perm( i ), d );
    }
};

template <class MemorySpace>
struct ParticleState
{
    using memory_space = MemorySpace;
    using Vec3View = Kokkos::View<double* [3], MemorySpace>;
    using ScalarView = Kokkos::View<double*, MemorySpace>;
    using IdView = Kokkos::View<ParticleId*, MemorySpace>;
    using TagView = Kokkos::View<int*, MemorySpace>;

    Vec3View x;         // position, m
    Vec3View v;         // velocity, m/s (at the start of a step: v_n; see kernels/Leapfrog.hpp)
    Vec3View omega;     // spin, rad/s
    Vec3View force;     // total force of the last evaluation, N (needed to restart bitwise)
    Vec3View torque;    // total torque of the last evaluation, N m
    ScalarView radius;  // m
    ScalarView mass;    // kg
    ScalarView inertia; // moment of inertia, kg m^2 (2/5 m r^2 for a solid sphere)
    IdView id;          // stable 64-bit id
    TagView group;      // material/group tag (e.g. 0 shell, 1 core)

    // The one list of per-particle fields, in a fixed order (also the file order): calls
    // f(name, state_1.field, state_2.field, ...) for every field, so that several states (e.g. on
    // host and device) can be walked together.
    template <class F, class... States>
    static void visitFields( F&& f, States&... s )
    {
        f( "position", s.x... );
        f( "velocity", s.v... );
        f( "spin", s.omega... );
        f( "force", s.force... );
        f( "torque", s.torque... );
        f( "radius", s.radius... );
        f( "mass", s.mass... );
        f( "inertia", s.inertia... );
        f( "id", s.id... );
        f( "group", s.group... );
    }

    // Applies f(name, view) to every per-particle field.
    template <class F>
    void forEachField( F&& f )
    {
        visitFields( f, *this );
    }
    template <class F>
    void forEachField( F&& f ) const
    {
        visitFields( f, *this );
    }

    ParticleState() { allocate( 0 ); }
    explicit ParticleState( Index n_owned, Index n_ghost = 0 )
    {
        allocate( 0 );
        resize( n_owned, n_ghost );
    }

    Index numOwned() const { return _n_owned; }
    Index numGhost() const { return _n_ghost; }
    Index size() const { return _n_owned + _n_ghost; }
    Index capacity() const { return x.extent( 0 ); }

    // The same Views with the ghosts counted as owned: a rank of a domain-decomposed run advances its
    // ghosts' first half-step itself, with their owners' arithmetic (core/app/run/RankDomain.hpp).
    ParticleState withGhostsAsOwned() const
    {
        ParticleState all = *this;
        all._n_owned = size();
        all._n_ghost = 0;
        return all;
    }

    // Sets the owned and ghost counts. Owned data in [0, min(old, new) owned) is preserved; ghosts
    // are not (they are refilled by every halo exchange). Capacity grows geometrically, never shrinks.
    void resize( Index n_owned, Index n_ghost = 0 )
    {
        const Index n = n_owned + n_ghost;
        if ( n > capacity() )
        {
            const Index grown = capacity() + capacity() / 2;
            const Index new_capacity = n > grown ? n : grown;
            forEachField( [&]( const char*, auto& view ) { Kokkos::resize( view, new_capacity ); } );
        }
        _n_owned = n_owned;
        _n_ghost = n_ghost;
    }

    // Reorders the owned particles: new slot i takes the particle that was in slot perm(i).
    // perm must be a permutation of [0, numOwned()). Ghosts are dropped (n_ghost = 0).
    template <class ExecSpace, class PermView>
    void permute( const ExecSpace& space, const PermView& perm )
    {
        static_assert( Kokkos::SpaceAccessibility<ExecSpace, MemorySpace>::accessible,
                       "ExecSpace cannot access state" );
        const Index n = _n_owned;
        if ( perm.extent( 0 ) != n )
            throw std::invalid_argument( "ParticleState::permute: permutation has " +
                                         std::to_string( perm.extent( 0 ) ) + " entries for " + std::to_string( n ) +
                                         " owned particles" );
        forEachField(
            [&]( const char* name, auto& view )
            {
                using ViewType = std::decay_t<decltype( view )>;
                ViewType out( Kokkos::view_alloc( Kokkos::WithoutInitializing, std::string( "rubble::" ) + name ),
                              view.extent( 0 ) );
                Kokkos::parallel_for( "rubble::ParticleState::permute", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
                                      PermuteCopy<ViewType, PermView>{ out, view, perm } );
                view = out;
            } );
        _n_ghost = 0;
    }

    // Sorts the owned particles by an unsigned key per particle (e.g. a Morton code or cell index)
    // and returns the permutation applied. Equal keys keep no particular order; pass unique keys
    // (e.g. combine with the id) when the order must be deterministic.
    template <class ExecSpace, class KeyView>
    Kokkos::View<Index*, MemorySpace> sortByKey( const ExecSpace& space, const KeyView& keys )
    {
        using KeyType = typename KeyView::non_const_value_type;
        static_assert( std::is_unsigned<KeyType>::value, "sort keys must be unsigned" );
        const Index n = _n_owned;
        Kokkos::View<Index*, MemorySpace> perm( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::sort_perm" ),
                                                n );
        if ( n == 0 )
            return perm;
        KeyType kmin = 0, kmax = 0;
        Kokkos::parallel_reduce(
            "rubble::ParticleState::sortByKey::bounds", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const Index i, KeyType& lo, KeyType& hi ) {
                if ( keys( i ) < lo )
                    lo = keys( i );
                if ( keys( i ) > hi )
                    hi = keys( i );
            },
            Kokkos::Min<KeyType>( kmin ), Kokkos::Max<KeyType>( kmax ) );
        auto sub_keys = Kokkos::subview( keys, Kokkos::make_pair( Index( 0 ), n ) );
        using SubKeys = decltype( sub_keys );
        using BinOp = Kokkos::BinOp1D<SubKeys>;
        const int nbins = static_cast<int>( n < 1024 ? n : n / 2 );
        Kokkos::BinSort<SubKeys, BinOp> sorter( sub_keys, BinOp( nbins, kmin, kmax ), true );
        sorter.create_permute_vector();
        auto p = sorter.get_permute_vector();
        Kokkos::parallel_for(
            "rubble::ParticleState::sortByKey::copy", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const Index i ) { perm( i ) = static_cast<Index>( p( i ) ); } );
        permute( space, perm );
        return perm;
    }

    // Restores the canonical order (ascending id): used before output so files do not depend on
    // the thread count or on sorting history.
    template <class ExecSpace>
    void sortById( const ExecSpace& space )
    {
        sortByKey( space, Kokkos::subview( id, Kokkos::make_pair( Index( 0 ), _n_owned ) ) );
    }

  private:
    void allocate( Index n )
    {
        forEachField( [&]( const char* name, auto& view )
                      { view = std::decay_t<decltype( view )>( std::string( "rubble::" ) + name, n ); } );
    }
    Index _n_owned = 0;
    Index _n_ghost = 0;
};

using HostState = ParticleState<Kokkos::HostSpace>;

// Deep copy of the owned particles of one state into another memory space (I/O boundaries only).
template <class DstSpace, class SrcSpace>
ParticleState<DstSpace> copyState( const ParticleState<SrcSpace>& src )
{
    ParticleState<DstSpace> dst( src.numOwned() );
    const auto rows = Kokkos::make_pair( Index( 0 ), src.numOwned() );
    ParticleState<SrcSpace>::visitFields(
        [&]( const char*, auto& dview, const auto& sview )
        {
            if constexpr ( std::decay_t<decltype( sview )>::rank == 1 )
                Kokkos::deep_copy( Kokkos::subview( dview, rows ), Kokkos::subview( sview, rows ) );
            else
                Kokkos::deep_copy( Kokkos::subview( dview, rows, Kokkos::ALL ),
                                   Kokkos::subview( sview, rows, Kokkos::ALL ) );
        },
        dst, src );
    return dst;
}
// The owned particles to read on the host (output, analysis): where the state already lives in host
// memory, the state itself (its Views shared, no copy: a copy is 156 bytes per particle at every
// snapshot, checkpoint and diagnostics row; docs/performance.md, "Memory"), else a copy. Callers
// read it only, and do not keep it past the step (it changes with the state).
template <class SrcSpace>
ParticleState<Kokkos::HostSpace> hostState( const ParticleState<SrcSpace>& src )
{
    if constexpr ( std::is_same_v<SrcSpace, Kokkos::HostSpace> )
        return src;
    else
        return copyState<Kokkos::HostSpace>( src );
}
} // namespace rubble

#include "ContactSolver.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace rubble
{
template <class ExecSpace>
ContactSolver<ExecSpace>::ContactSolver( const ContactParams& params )
    : _params( params ), _walls( "rubble::ContactSolver::walls", params.walls.size() )
{
    auto h = Kokkos::create_mirror_view( _walls );
    for ( std::size_t w = 0; w < params.walls.size(); ++w )
        h( w ) = params.walls[w];
    Kokkos::deep_copy( _walls, h );
}

template <class ExecSpace>
bool ContactSolver<ExecSpace>::needsRebuild( const ExecSpace& space, const ParticleState<MemSpace>& p, double t )
{
    if ( !_valid || p.numOwned() != _n_built || p.size() != _n_all_built )
        return true;
    if ( _params.rebuild_every_steps > 0 && _evaluations_since_build >= _params.rebuild_every_steps )
        return true;
    const TwoLargest moved = largestDisplacements( space, _x_built, p.x, p.size() );
    double wall_d = 0.0;
    for ( const auto& w : _params.walls )
        wall_d = std::max( wall_d, norm( w.offset( t ) - w.offset( _t_built ) ) );
    // Two particles approach by at most the sum of their displacements, so by at most the sum of
    // the two largest (a single mover may cross the whole skin); a particle and a wall by d + wall_d.
    double pair_d = moved.first + moved.second;
    // Without walls only pair distances matter: the displacement other than the pile's rigid motion
    // since the build bounds them as well (RigidMotionFit.hpp), and a spinning pile keeps its list.
    _have_motion = false;
    if ( _params.walls.empty() && pair_d >= _cells.skin )
    {
        const RigidMotion motion = _fit.fit( space, _x_built, p.x, p.size() );
        _motion = motion;
        _have_motion = true;
        // Spheres that left the pile may move by their own clearance (FlyerClearance.hpp). Its test
        // holds wherever the two largest residuals' does (its rest is a subset of all), so it alone
        // takes the residual pass.
        if ( _flyers.count() > 0 )
            return !_flyers.listHolds( space, _x_built, p.x, p.size(), motion, _cells.skin );
        if ( motion.valid )
        {
            const TwoLargest r = RigidMotionFit<ExecSpace>::largestResiduals( space, _x_built, p.x, p.size(), motion );
            pair_d = std::min( pair_d, r.first + r.second );
        }
    }
    return pair_d >= _cells.skin || ( !_params.walls.empty() && moved.first + wall_d >= _cells.skin );
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::build( const ExecSpace& space, const ParticleState<MemSpace>& p, double t )
{
    // The same particles as at the last build, all of them here (no ghosts): flyers can be chosen.
    const bool same_particles = _valid && p.numOwned() == _n_built && p.size() == _n_all_built;
    _pairs.releaseShares(); // (scratch until the next evaluation: not held beside the carried history)
    // History to carry: an imported checkpoint if one is pending, else the touching contacts now.
    _history.collect( space, _pairs.slots, _pairs.keys(), _wall_list.slots, _wall_list.keys() );
    _history.import_pending = false;

    _cells.build( space, p, _params.skin );
    _stats.r_min = _cells.r_min;
    _pairs.build( space, p, _cells, _share.mine ); // several ranks: this rank's share of the pairs
    _stats.candidate_pairs = _pairs.slots.size;
    _wall_list.build( space, p, _walls, _cells.skin, t );
    _cells.release(); // (25 bytes per particle that no step needs until the next build)
    _history.apply( space, _pairs.slots, _pairs.keys(), _wall_list.slots, _wall_list.keys() );
    _history.release();
    // Pair slots start as touching until evaluated (so that the first evaluation ends the carried
    // history of every pair now apart: the lanes then skip the apart slots that were already apart,
    // whose history is zero), wall slots as not.
    ensureSize( _contact_count, p.numOwned(), "rubble::ContactSolver::contact_count" );
    Kokkos::deep_copy( space,
                       Kokkos::subview( _pairs.slots.active, Kokkos::make_pair( Index( 0 ), _pairs.slots.size ) ), 1 );
    Kokkos::deep_copy(
        space, Kokkos::subview( _wall_list.slots.active, Kokkos::make_pair( Index( 0 ), _wall_list.slots.size ) ), 0 );
    if ( same_particles && _have_motion && p.size() == p.numOwned() )
        _flyers.choose( space, _x_built, p.x, p.radius, p.size(), _motion, _cells.skin );
    else
        _flyers.clear();
    _have_motion = false;
    _stats.flyers = _flyers.count();
    if ( _x_built.extent( 0 ) != p.size() ) // (not reallocated at every build: no second copy at the peak)
        _x_built =
            Vec3View( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::ContactSolver::x_built" ), p.size() );
    Kokkos::deep_copy( space, _x_built,
                       Kokkos::subview( p.x, Kokkos::make_pair( Index( 0 ), p.size() ), Kokkos::ALL ) );
    _t_built = t;
    _evaluations_since_build = 0;
    _n_built = p.numOwned();
    _n_all_built = p.size();
    _valid = true;
    ++_stats.builds;
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::setOwnedMask( const Kokkos::View<std::uint8_t*, MemSpace>& mine )
{
    _share.mine = mine;
    if ( mine.extent( 0 ) == 0 )
        return;
    auto h = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), mine );
    std::vector<Index> own;
    for ( Index i = 0; i < h.extent( 0 ); ++i )
        if ( h( i ) )
            own.push_back( i );
    _share.particles =
        IndexView( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::ContactSolver::mine" ), own.size() );
    auto hp = Kokkos::create_mirror_view( _share.particles );
    std::copy( own.begin(), own.end(), hp.data() );
    Kokkos::deep_copy( _share.particles, hp );
    _valid = false; // the pair list keeps this rank's pairs from the rebuild on
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::addForces( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3View& v,
                                          const Vec3View& w, double t, double dt )
{
    {
        const ScopedPhase timed( _timers, Phase::ContactLists );
        if ( needsRebuild( space, p, t ) )
            build( space, p, t );
    }
    const ScopedPhase timed( _timers, Phase::ContactForces );
    const SpringDashpotSlider model( _params.material ); // the contact model (SPEC "Contact")
    // (fewSlotsTouch: whether the lanes sort the slots; then, with this evaluation's count, whether
    // the gather weighs the shares. The same bits either way, only the speed differs.)
    const PartnerTerms terms{ !_params.scatter || _params.keep_pair_forces, _params.scatter };
    const bool prefetch = _params.prefetch_any_size || prefetchesSlotData( _pairs.slots.size );
    const ContactCounts pairs =
        evaluatePairSlots( space, model, p, v, w, _pairs, dt, _share, _params.lanes, fewSlotsTouch(), terms, prefetch );
    const ContactCounts walls =
        evaluateWallSlots( space, model, p, v, w, _walls, _wall_list, t, dt, _share, _params.lanes );
    _stats.pair_contacts = pairs.touching;
    _stats.wall_contacts = walls.touching;
    _stats.max_overlap = std::max( pairs.max_overlap, walls.max_overlap );
    gatherContactForces( space, p, _pairs, _wall_list, _contact_count, _share, fewSlotsTouch(), prefetch );
    ++_evaluations_since_build;
}

template <class ExecSpace>
PairHistoryTable ContactSolver<ExecSpace>::exportPairHistory() const
{
    return ContactHistoryStore<ExecSpace>::pairTable( _pairs.slots, _pairs.keys() );
}

template <class ExecSpace>
PairHistoryBlocks ContactSolver<ExecSpace>::exportPairHistoryBlocks() const
{
    return ContactHistoryStore<ExecSpace>::pairBlocks( _pairs.slots, _pairs.keys() );
}

template <class ExecSpace>
WallHistoryTable ContactSolver<ExecSpace>::exportWallHistory() const
{
    return ContactHistoryStore<ExecSpace>::wallTable( _wall_list.slots, _wall_list.keys() );
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::importHistory( const PairHistoryTable& pairs, const WallHistoryTable& walls )
{
    _history.seed( pairs, walls );
    _valid = false;
}

template <class ExecSpace>
std::vector<double> ContactSolver<ExecSpace>::scatterGroups() const
{
    if ( !_pairs.groups.cover( _pairs.n_owners ) )
        return {};
    return std::vector<double>( std::begin( _pairs.groups.start ), std::end( _pairs.groups.start ) );
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::setScatterGroups( const std::vector<double>& starts, const std::string& source )
{
    ScatterGroups g;
    bool ok = starts.size() == std::size_t( kScatterGroups + 1 ) && starts[0] == 0.0;
    for ( std::size_t k = 0; ok && k < starts.size(); ++k )
    {
        ok = starts[k] < 9.0e15 && starts[k] == std::floor( starts[k] ) && ( k == 0 || starts[k] >= starts[k - 1] );
        if ( ok )
            g.start[k] = static_cast<Index>( starts[k] );
    }
    if ( !ok )
        throw std::runtime_error( source + ": the scatter's owner groups must be " +
                                  std::to_string( kScatterGroups + 1 ) +
                                  " ascending whole numbers from 0 (the first owner of each group, then the "
                                  "owner count); the file is damaged or not a rubble checkpoint" );
    _pairs.groups = g;
    _pairs.releaseRows(); // (rebuilt with these groups at the next evaluation)
}

template <class ExecSpace>
typename ContactSolver<ExecSpace>::PairForceTable ContactSolver<ExecSpace>::exportPairForces() const
{
    PairForceTable t;
    const auto keys = onHost( _pairs.keys() );
    const auto order = ContactHistoryStore<ExecSpace>::touchingOrder( _pairs.slots, keys, false );
    if ( order.empty() )
        return t;
    if ( !_pairs.hasShares() )
        throw std::logic_error( "rubble::ContactSolver::exportPairForces: the pair forces were not kept "
                                "(contact.force_sum = \"scatter\" without keepPairForces(true))" );
    auto out = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _pairs.partner );
    auto sj = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _pairs.slot_j );
    for ( Index s : order )
    {
        t.i.push_back( keys.owner( s ) );
        t.j.push_back( sj( s ) );
        t.force_i.insert( t.force_i.end(), { out( s ).force_i.x, out( s ).force_i.y, out( s ).force_i.z } );
    }
    return t;
}

template <class ExecSpace>
bool ContactSolver<ExecSpace>::findPairHistory( ParticleId a, ParticleId b, ContactHistory& h ) const
{
    const auto t = exportPairHistory();
    auto at = [&]( const std::vector<double>& v, std::size_t k )
    { return Vec3( v[3 * k], v[3 * k + 1], v[3 * k + 2] ); };
    for ( std::size_t k = 0; k < t.size(); ++k )
        if ( ( t.id_pair[2 * k] == a && t.id_pair[2 * k + 1] == b ) ||
             ( t.id_pair[2 * k] == b && t.id_pair[2 * k + 1] == a ) )
        {
            h.delta_s = at( t.delta_s, k );
            h.delta_r = at( t.delta_r, k );
            h.normal_prev = at( t.normal_prev, k );
            h.delta_t = t.twist[k];
            return true;
        }
    return false;
}

#ifdef KOKKOS_ENABLE_SERIAL
template class ContactSolver<Kokkos::Serial>;
#endif
#ifdef KOKKOS_ENABLE_OPENMP
template class ContactSolver<Kokkos::OpenMP>;
#endif
#ifdef KOKKOS_ENABLE_CUDA
template class ContactSolver<Kokkos::Cuda>;
#endif
#ifdef KOKKOS_ENABLE_HIP
template class ContactSolver<Kokkos::Experimental::HIP>;
#endif
} // namespace rubble

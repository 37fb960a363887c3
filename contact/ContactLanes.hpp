#pragma once
// A batch of contacts (pairs, or walls) evaluated together in vector lanes (the host kernels of
// ContactForces.hpp): each field of the inputs, the histories and the results is an array over the
// batch (structure of arrays), and one loop runs the geometry and the model's branch-free law
// (evaluate<true, Lean>, SpringDashpotSlider.hpp) over the batch, which the compiler turns into vector
// instructions (AVX2: 4 contacts per instruction). Every lane computes what the one-contact
// evaluation computes, in the same order, so the bits are the same (no fused multiply-adds:
// -ffp-contract=off). A lane whose branch-free evaluation is not its exact one (the model says so:
// eagerIsExact) is marked and evaluated on its own by the kernel.
#include "ContactGeometry.hpp"
#include "ContactHistory.hpp"

namespace rubble
{
// Contacts per batch on the host: 16 where the contact kernels are compiled for AVX2 or wider
// (RUBBLE_NATIVE; contact/CMakeLists.txt; 16 was 5% faster than 8 with 64 owners per work item,
// docs/performance.md), else 1, the one-contact kernel: with SSE2's two lanes the branch-free law
// (both cases of every branch computed) is slower than the branches.
#if defined( __AVX2__ )
inline constexpr int kHostContactLanes = 16;
#else
inline constexpr int kHostContactLanes = 1;
#endif

template <int W>
struct Vec3Lanes
{
    double x[W], y[W], z[W];
    KOKKOS_FORCEINLINE_FUNCTION Vec3 get( int l ) const { return Vec3( x[l], y[l], z[l] ); }
    KOKKOS_FORCEINLINE_FUNCTION void put( int l, const Vec3& a )
    {
        x[l] = a.x;
        y[l] = a.y;
        z[l] = a.z;
    }
};

// The two particles of each pair: what pairContact reads.
template <int W>
struct PairInputLanes
{
    Vec3Lanes<W> xi, xj, vi, vj, wi, wj;
    double ri[W], rj[W], mi[W], mj[W];
    KOKKOS_FORCEINLINE_FUNCTION ContactPoint contact( int l ) const
    {
        return pairContact( xi.get( l ), xj.get( l ), ri[l], rj[l], mi[l], mj[l], vi.get( l ), vj.get( l ), wi.get( l ),
                            wj.get( l ) );
    }
};

// Contacts whose geometry is already computed (wall contacts: a plane's distance is cheaper than
// the lanes' copies of its inputs): the ContactPoint's fields.
template <int W>
struct PointInputLanes
{
    Vec3Lanes<W> n, v_c, dw;
    double overlap[W], l_i[W], l_j[W], roll_lever[W], R[W], mu[W], spin_n[W];
    KOKKOS_FORCEINLINE_FUNCTION ContactPoint contact( int l ) const
    {
        ContactPoint c;
        c.n = n.get( l );
        c.overlap = overlap[l];
        c.l_i = l_i[l];
        c.l_j = l_j[l];
        c.roll_lever = roll_lever[l];
        c.R = R[l];
        c.mu = mu[l];
        c.v_c = v_c.get( l );
        c.dw = dw.get( l );
        c.spin_n = spin_n[l];
        return c;
    }
    KOKKOS_FORCEINLINE_FUNCTION void put( int l, const ContactPoint& c )
    {
        n.put( l, c.n );
        overlap[l] = c.overlap;
        l_i[l] = c.l_i;
        l_j[l] = c.l_j;
        roll_lever[l] = c.roll_lever;
        R[l] = c.R;
        mu[l] = c.mu;
        v_c.put( l, c.v_c );
        dw.put( l, c.dw );
        spin_n[l] = c.spin_n;
    }
};

template <int W>
struct HistoryLanes
{
    Vec3Lanes<W> delta_s, delta_r, normal_prev;
    double delta_t[W];
    KOKKOS_FORCEINLINE_FUNCTION ContactHistory get( int l ) const
    {
        ContactHistory h;
        h.delta_s = delta_s.get( l );
        h.delta_r = delta_r.get( l );
        h.normal_prev = normal_prev.get( l );
        h.delta_t = delta_t[l];
        return h;
    }
    KOKKOS_FORCEINLINE_FUNCTION void put( int l, const ContactHistory& h )
    {
        delta_s.put( l, h.delta_s );
        delta_r.put( l, h.delta_r );
        normal_prev.put( l, h.normal_prev );
        delta_t[l] = h.delta_t;
    }
};

template <int W>
struct ResultLanes
{
    Vec3Lanes<W> force_i, torque_i, torque_j;
    double overlap[W]; // > 0: touching (else the law's output is meaningless: the contact ended)
    double exact[W];   // 1: the lane's result is the contact's; 0: evaluate it on its own
    KOKKOS_FORCEINLINE_FUNCTION ContactResult get( int l ) const
    {
        return ContactResult{ force_i.get( l ), torque_i.get( l ), torque_j.get( l ) };
    }
};

// One batch of up to W contacts: inputs (PairInputLanes, PointInputLanes) and histories in,
// histories and results out.
template <int W, template <int> class Input>
struct LaneBatch
{
    Input<W> in;
    HistoryLanes<W> hist;
    ResultLanes<W> out;
};
template <int W>
using PairLanes = LaneBatch<W, PairInputLanes>;
template <int W>
using WallLanes = LaneBatch<W, PointInputLanes>;

// The geometry and the law over lanes [0, n) (the loop that vectorises; no branches inside), in the
// model's lanes form (Lean: evaluate<true, Lean>, exact where eagerIsExact<Lean>). Host only, and
// not inlined: inlined into the kernel, GCC 12 no longer if-converts the loop.
template <bool Lean, class Model, int W, template <int> class Input>
[[gnu::noinline]] void evaluateLanesAs( const Model& model, LaneBatch<W, Input>& b, int n, double dt )
{
    const Model m = model; // (a local copy: no aliasing with the lanes)
    const Input<W>& in = b.in;
    HistoryLanes<W>& hist = b.hist;
    ResultLanes<W>& out = b.out;
    for ( int l = 0; l < n; ++l )
    {
        const ContactPoint cp = in.contact( l );
        ContactHistory h = hist.get( l );
        out.exact[l] = m.template eagerIsExact<Lean>( cp, dt, h ) ? 1.0 : 0.0;
        const ContactResult r = m.template evaluate<true, Lean>( cp, dt, h );
        hist.put( l, h );
        out.force_i.put( l, r.force_i );
        out.torque_i.put( l, r.torque_i );
        out.torque_j.put( l, r.torque_j );
        out.overlap[l] = cp.overlap;
    }
}

template <class Model, int W, template <int> class Input>
void evaluateLanes( const Model& model, LaneBatch<W, Input>& b, int n, double dt )
{
    if ( model.leanLanes() )
        evaluateLanesAs<true>( model, b, n, dt );
    else
        evaluateLanesAs<false>( model, b, n, dt );
}
} // namespace rubble

#pragma once
// The contact law of SPEC "Contact" (paper Eqs. 2-12), the first contact model of the generic
// kernels (ContactForces.hpp): the shared spring-dashpot-slider element and the full model
// (normal, tangential, twisting, rolling). Forces and torques are those on particle i; j gets the
// reaction. A model is a type with evaluate(const ContactPoint&, double dt, ContactHistory&) ->
// ContactResult (ContactGeometry.hpp); another law (Hertz-Mindlin) is another such file.
//
// Every case of the law is written `either<Eager>(condition, case a, case b)` (core/Types.hpp): with
// Eager = false a branch, with Eager = true both cases computed and one selected, without branches,
// so that ContactForces.hpp's loop over a batch of contacts runs in vector lanes (AVX2: 4 contacts
// per instruction). The value is the same either way, bit for bit.
#include "ContactGeometry.hpp"
#include "ContactHistory.hpp"
#include "ContactMaterial.hpp"

#include <cmath>

namespace rubble
{
// Keeps a spring in the current tangent plane with its length preserved: project out the normal
// part, then restore the length. This alone is contact.spring_frame = "normal" (the update before
// the frame-indifference fix): it follows a change of n but not a turn of the pair about n.
template <bool Eager = false>
KOKKOS_FORCEINLINE_FUNCTION Vec3 rotateIntoPlane( const Vec3& delta, const Vec3& n )
{
    const double len2 = norm2( delta );
    const Vec3 t = delta - dot( delta, n ) * n;
    const double t2 = norm2( t );
    return either<Eager>(
        len2 == 0.0, [&] { return delta; },
        [&]
        {
            return either<Eager>(
                t2 == 0.0, [&] { return Vec3(); }, [&] { return Kokkos::Experimental::sqrt( len2 / t2 ) * t; } );
        } );
}

// cos and sin of the turn about n, phi = spin_n dt. The turn per step is small (Omega dt ~ 1e-4
// rad in a spin-up): below 1e-2 rad the series to phi^6 / phi^7 is exact in double precision (the
// next terms < 3e-21 relative), where libm's sincos took 5% of the contact kernel's time. The
// lanes use the series alone (branch-free); a contact that needs libm is evaluated on its own.
struct TurnTrig
{
    double cos_phi = 1, sin_phi = 0;
};
KOKKOS_FORCEINLINE_FUNCTION bool turnTrigBySeries( double phi ) { return Kokkos::Experimental::fabs( phi ) < 1e-2; }
template <bool Eager = false>
KOKKOS_FORCEINLINE_FUNCTION TurnTrig turnTrig( double phi )
{
    const double p2 = phi * phi;
    TurnTrig t;
    if ( Eager || turnTrigBySeries( phi ) )
    {
        t.cos_phi = 1.0 - 0.5 * p2 * ( 1.0 - p2 * ( 1.0 / 12.0 ) * ( 1.0 - p2 * ( 1.0 / 30.0 ) ) );
        t.sin_phi = phi * ( 1.0 - p2 * ( 1.0 / 6.0 ) * ( 1.0 - p2 * ( 1.0 / 20.0 ) * ( 1.0 - p2 * ( 1.0 / 42.0 ) ) ) );
    }
    else
    {
        t.cos_phi = Kokkos::Experimental::cos( phi );
        t.sin_phi = Kokkos::Experimental::sin( phi );
    }
    return t;
}

// SPEC "Contact", tangential spring: every step the stored springs turn with the pair, their
// length kept: by the smallest rotation that takes last step's normal n_prev to n, and about n by
// the pair's mean spin (spin_n dt; paper: "adjusted based on the rotation of the contact plane
// around the vector n"). Without the second turn a stuck spring keeps its inertial direction while
// a spinning body turns under it (first order in Omega dt, and it accumulates). Rigid motion of the
// pair with the spin along n is followed exactly; with a general spin the composition matches the
// rigid rotation to second order per step (tests/test_contact_laws.cpp). The turn is set up once
// per contact (one sin, one cos) and applied to delta_S and delta_R; a final projection onto the
// tangent plane removes round-off. Under contact.spring_frame = "normal" (not frame-indifferent),
// and where the normal flipped, only the projection at the spring's length (rotateIntoPlane) is applied.
struct PairTurn
{
    Vec3 n;                      // this step's normal
    bool follow_normal = false;  // turn n_prev -> n (Rodrigues about s = n_prev x n, no trigonometry)
    Vec3 s;                      //   R v = v + s x v + s x (s x v) / (1 + n_prev.n)
    double inv_one_plus_dot = 0; //   (undefined for n = -n_prev: then only the projection)
    bool spin = false;           // turn about n by phi = spin_n dt (Rodrigues)
    TurnTrig trig;

    // Whether the springs follow the normal from n_prev to n_now (else only the projection): the
    // "pair" update of a contact that had a normal not flipped since (n_prev = 0: a new contact, or
    // springs set without a normal: no plane to follow from. `&`, not `&&`: no branches).
    KOKKOS_FORCEINLINE_FUNCTION static bool follows( bool pair, const Vec3& n_prev, const Vec3& n_now )
    {
        return pair & ( dot( n_prev, n_now ) > -0.5 ) & ( norm2( n_prev ) > 0.0 );
    }

    // pair: the "pair" update, else the "normal" one (the projection alone). A new contact has
    // n_prev = 0: nothing to follow (projection at length).
    template <bool Eager = false>
    KOKKOS_FORCEINLINE_FUNCTION static PairTurn make( bool pair, const Vec3& n_prev, const Vec3& n_now, double phi )
    {
        PairTurn t;
        t.n = Vec3( n_now.x, n_now.y, n_now.z ); // (by component: an aggregate copy stops the vectoriser)
        const double c = dot( n_prev, n_now );
        t.follow_normal = follows( pair, n_prev, n_now );
        t.s = cross( n_prev, n_now );
        t.inv_one_plus_dot = 1.0 / ( 1.0 + c );
        t.spin = pair & ( phi != 0.0 );
        t.trig = turnTrig<Eager>( phi );
        return t;
    }

    // Lean (the lanes' form, with Eager): the follow_normal case only, whatever follow_normal is.
    template <bool Eager = false, bool Lean = false>
    KOKKOS_FORCEINLINE_FUNCTION Vec3 apply( const Vec3& delta ) const
    {
        const double cp = trig.cos_phi, sp = trig.sin_phi;
        return either<Eager>(
            Lean || follow_normal,
            [&]
            {
                // delta lies in the plane of n_prev (it was projected there, and its increments
                // u_t dt, omega_R dt are tangential); the rotation n_prev -> n takes it into the plane
                // of n and keeps its length, the turn about n keeps both (so its part along n, zero to
                // round-off, is left out). What is left off the plane is round-off: project it out;
                // the length changes by its square, below round-off, so it is not restored.
                const Vec3 sv = cross( s, delta );
                const Vec3 d = delta + sv + inv_one_plus_dot * cross( s, sv );
                const Vec3 e = either<Eager>(
                    spin, [&] { return cp * d + sp * cross( n, d ); }, [&] { return d; } );
                return e - dot( e, n ) * n;
            },
            [&]
            {
                // (a new contact, a flipped normal, or the "normal" update)
                const Vec3 d = either<Eager>(
                    spin, [&] { return cp * delta + sp * cross( n, delta ) + ( ( 1.0 - cp ) * dot( n, delta ) ) * n; },
                    [&] { return delta; } );
                if constexpr ( Lean )
                    return Vec3(); // (not computed: the caller evaluates such a contact on its own)
                else
                    return rotateIntoPlane<Eager>( d, n );
            } );
    }
};

// The shared element of Eqs. (2), (4), (9): a spring k on the displacement delta (already
// advanced by rate*dt), a dashpot c on the rate, and a slider at `limit`.
//  - The spring slips when |k delta| >= limit: delta is cut back so that k |delta| = limit (SPEC).
//  - The element's output is k delta + c rate, capped in magnitude at `limit`: the paper's Eq. (2)
//    takes "the vector of least magnitude" of the two, so the dashpot can never push a contact
//    past its Coulomb (or twisting/rolling) limit. (When delta = 0, e.g. at the first touch, the
//    direction of the capped force is that of k delta + c rate.)
template <bool Eager = false>
KOKKOS_FORCEINLINE_FUNCTION Vec3 springDashpotSlider( double k, double c, Vec3& delta, const Vec3& rate, double limit )
{
    const double spring = k * norm( delta );
    delta = either<Eager>(
        spring >= limit,
        [&]
        {
            return either<Eager>(
                spring > 0.0, [&] { return ( limit / spring ) * delta; }, [&] { return Vec3(); } );
        },
        [&] { return delta; } );
    const Vec3 out = k * delta + c * rate;
    const double mag = norm( out );
    return either<Eager>(
        mag > limit, [&] { return ( limit / mag ) * out; }, [&] { return out; } );
}

// The same element for a displacement along a fixed axis (twisting about n): scalars, the same
// rules (slip when k |delta| >= limit; output capped at limit).
template <bool Eager = false>
KOKKOS_FORCEINLINE_FUNCTION double springDashpotSlider( double k, double c, double& delta, double rate, double limit )
{
    const double spring = k * Kokkos::Experimental::fabs( delta );
    delta = either<Eager>(
        spring >= limit,
        [&]
        {
            return either<Eager>(
                spring > 0.0, [&] { return ( limit / spring ) * delta; }, [&] { return 0.0; } );
        },
        [&] { return delta; } );
    const double out = k * delta + c * rate;
    return select( Kokkos::Experimental::fabs( out ) > limit, select( out > 0.0, limit, -limit ), out );
}

// The full model: linear spring-dashpot normal force, tangential stick-slip, twisting and rolling
// spring-dashpot-sliders with Jiang et al.'s (2015) beta parameters.
struct SpringDashpotSlider
{
    ContactMaterial m;
    // Per-material constants, so that no contact evaluates a logarithm: C = c_hat sqrt(k mu) with
    // c_hat = -2 ln(eps) / sqrt(pi^2 + ln^2 eps) (the SPEC formula rearranged).
    double c_hat_n = 0, c_hat_t = 0, sqrt_kt_ratio = 0;

    SpringDashpotSlider() = default;
    explicit SpringDashpotSlider( const ContactMaterial& mat )
        : m( mat ), c_hat_n( dampingCoefficient( 1.0, 1.0, mat.eps_n ) ),
          c_hat_t( dampingCoefficient( 1.0, 1.0, mat.eps_t ) ), sqrt_kt_ratio( std::sqrt( mat.kt_over_kn ) )
    {
    }

    // The lanes' form (ContactLanes.hpp) is evaluate<true, leanLanes()>: branch-free, and in the
    // "pair" frame (Lean) with the springs' turn of a contact that follows its last normal only: a
    // new contact or a flipped normal (a few per step) goes to the one-contact evaluation, which saves
    // the lanes the projection's square root and division on both springs (the 20k peer bed, one
    // thread: 2.37-2.41 -> 2.24-2.26 s, docs/performance.md).
    KOKKOS_FORCEINLINE_FUNCTION bool leanLanes() const { return m.spring_frame_pair; }
    // Whether the lanes' evaluation of this contact (history `before` it) is its exact one: the
    // turn's trigonometry by the series (turnTrig) and, Lean, a turn that follows the normal. Else the
    // kernels evaluate it on its own.
    template <bool Lean = false>
    KOKKOS_FORCEINLINE_FUNCTION bool eagerIsExact( const ContactPoint& c, double dt,
                                                   const ContactHistory& before = ContactHistory() ) const
    {
        return turnTrigBySeries( c.spin_n * dt ) &&
               ( !Lean || PairTurn::follows( m.spring_frame_pair, before.normal_prev, c.n ) );
    }

    // Advances the history by dt (0 for an evaluation that does not advance time) and returns the
    // forces and torques. c.overlap must be > 0. Eager: without branches (see the top of the file);
    // Lean: the lanes' form (leanLanes), exact only where eagerIsExact<true> says so.
    template <bool Eager = false, bool Lean = false>
    KOKKOS_FORCEINLINE_FUNCTION ContactResult evaluate( const ContactPoint& c, double dt, ContactHistory& h ) const
    {
        ContactResult out;
        // Normal (Eq. 2): F_N = -k_N x n + C_N u_n = (-k_N x + C_N u_n.n) n, |F_N| = |-k_N x + C_N u_n.n|.
        const double v_n = dot( c.v_c, c.n );
        const Vec3 u_t = c.v_c - v_n * c.n;
        const double sqrt_k_mu = Kokkos::Experimental::sqrt( m.k_n * c.mu );
        const double c_n = c_hat_n * sqrt_k_mu;
        const double f_n_along = -m.k_n * c.overlap + c_n * v_n;
        const Vec3 f_n = f_n_along * c.n;
        const double fn = Kokkos::Experimental::fabs( f_n_along );

        // Tangential (Eq. 2): delta_S turned with the pair (PairTurn), advanced by u_t dt, Coulomb slider.
        const double k_s = m.kS();
        const double c_s = c_hat_t * sqrt_kt_ratio * sqrt_k_mu;
        const PairTurn turn = PairTurn::make<Eager>( m.spring_frame_pair, h.normal_prev, c.n, c.spin_n * dt );
        h.delta_s = turn.apply<Eager, Lean>( h.delta_s );
        h.delta_s += dt * u_t;
        const Vec3 f_s = springDashpotSlider<Eager>( k_s, c_s, h.delta_s, u_t, m.mu_s * fn );

        const double bR = m.beta * c.R;
        const double bR2 = bR * bR;
        // Twisting (Eqs. 3-5, 11-12): omega_T = (dw.n) n; delta_T = delta_t n stays along the
        // normal (a scalar: it turns with n by construction).
        const double w_tn = dot( c.dw, c.n );
        const Vec3 w_t = w_tn * c.n;
        h.delta_t += dt * w_tn;
        const Vec3 m_t =
            springDashpotSlider<Eager>( 2.0 * k_s * bR2, 2.0 * c_s * bR2, h.delta_t, w_tn, m.mu_t * bR * m.mu_s * fn ) *
            c.n;

        // Rolling (Eqs. 6-12): omega_R = dw - (dw.n) n + 1/2 (1/l_i - 1/l_j) n x u_t; delta_R turned like delta_S.
        const Vec3 w_r = ( c.dw - w_t ) + c.roll_lever * cross( c.n, u_t );
        h.delta_r = turn.apply<Eager, Lean>( h.delta_r );
        h.delta_r += dt * w_r;
        const Vec3 m_r = springDashpotSlider<Eager>( m.k_n * bR2, c_n * bR2, h.delta_r, w_r, m.mu_r * bR * fn );

        h.normal_prev = Vec3( c.n.x, c.n.y, c.n.z ); // (by component, as in PairTurn::make)
        out.force_i = f_n + f_s;
        const Vec3 n_x_fs = cross( c.n, f_s );
        out.torque_i = c.l_i * n_x_fs + m_t + m_r;
        out.torque_j = c.l_j * n_x_fs - m_t - m_r;
        return out;
    }
};
} // namespace rubble

#pragma once
// Basic types shared by every module: sizes, ids and a small 3-vector usable inside kernels.
#include <Kokkos_Core.hpp>

#include <cstdint>

namespace rubble
{
using ParticleId = std::uint64_t; // stable across sorting, migration and restart
using Index = std::size_t;        // particle counts and offsets (never int)

// 3-vector for kernel arithmetic; state itself lives in Views of double[3].
struct Vec3
{
    double x = 0, y = 0, z = 0;

    Vec3() = default;
    KOKKOS_INLINE_FUNCTION Vec3( double a, double b, double c ) : x( a ), y( b ), z( c ) {}
    KOKKOS_INLINE_FUNCTION double& operator[]( int d ) { return d == 0 ? x : ( d == 1 ? y : z ); }
    KOKKOS_INLINE_FUNCTION double operator[]( int d ) const { return d == 0 ? x : ( d == 1 ? y : z ); }
    KOKKOS_INLINE_FUNCTION Vec3& operator+=( const Vec3& o )
    {
        x += o.x;
        y += o.y;
        z += o.z;
        return *this;
    }
    KOKKOS_INLINE_FUNCTION Vec3& operator-=( const Vec3& o )
    {
        x -= o.x;
        y -= o.y;
        z -= o.z;
        return *this;
    }
    KOKKOS_INLINE_FUNCTION Vec3& operator*=( double s )
    {
        x *= s;
        y *= s;
        z *= s;
        return *this;
    }
};

KOKKOS_INLINE_FUNCTION Vec3 operator+( Vec3 a, const Vec3& b ) { return a += b; }
KOKKOS_INLINE_FUNCTION Vec3 operator-( Vec3 a, const Vec3& b ) { return a -= b; }
KOKKOS_INLINE_FUNCTION Vec3 operator-( const Vec3& a ) { return Vec3( -a.x, -a.y, -a.z ); }
KOKKOS_INLINE_FUNCTION Vec3 operator*( double s, Vec3 a ) { return a *= s; }
KOKKOS_INLINE_FUNCTION Vec3 operator*( Vec3 a, double s ) { return a *= s; }
KOKKOS_INLINE_FUNCTION double dot( const Vec3& a, const Vec3& b ) { return a.x * b.x + a.y * b.y + a.z * b.z; }
KOKKOS_INLINE_FUNCTION Vec3 cross( const Vec3& a, const Vec3& b )
{
    return Vec3( a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x );
}
KOKKOS_INLINE_FUNCTION double norm2( const Vec3& a ) { return dot( a, a ); }
KOKKOS_INLINE_FUNCTION double norm( const Vec3& a ) { return Kokkos::Experimental::sqrt( dot( a, a ) ); }

// c ? a : b with both computed.
KOKKOS_FORCEINLINE_FUNCTION double select( bool c, double a, double b ) { return c ? a : b; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 select( bool c, const Vec3& a, const Vec3& b )
{
    return Vec3( c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z );
}

// c ? a() : b(). Eager = false: a branch, one side computed (scalar code, a GPU thread). Eager =
// true: both sides computed, then select: branch-free, so that a loop over a batch of contacts
// vectorises (the contact law in ContactForces.hpp's lanes). The value is the same either way.
template <bool Eager, class A, class B>
KOKKOS_FORCEINLINE_FUNCTION auto either( bool c, const A& a, const B& b )
{
    if constexpr ( Eager )
    {
        const auto va = a();
        const auto vb = b();
        return select( c, va, vb );
    }
    else
        return c ? a() : b();
}

// Load/store a row of an (N x 3) View as a Vec3.
template <class View>
KOKKOS_INLINE_FUNCTION Vec3 load3( const View& v, Index i )
{
    return Vec3( v( i, 0 ), v( i, 1 ), v( i, 2 ) );
}
template <class View>
KOKKOS_INLINE_FUNCTION void store3( const View& v, Index i, const Vec3& a )
{
    v( i, 0 ) = a.x;
    v( i, 1 ) = a.y;
    v( i, 2 ) = a.z;
}
} // namespace rubble

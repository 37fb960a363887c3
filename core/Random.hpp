#pragma once
// xoshiro256** (Blackman & Vigna 2018): a small, fast generator whose whole state (4 x uint64) is
// stored in checkpoints, so a restarted run draws the same numbers as an uninterrupted one.
#include <array>
#include <cstdint>

namespace rubble
{
class Random
{
  public:
    explicit Random( std::uint64_t seed = 0 )
    {
        // SplitMix64 expands the seed into a well-mixed state.
        for ( auto& s : _s )
        {
            seed += 0x9e3779b97f4a7c15ULL;
            std::uint64_t z = seed;
            z = ( z ^ ( z >> 30 ) ) * 0xbf58476d1ce4e5b9ULL;
            z = ( z ^ ( z >> 27 ) ) * 0x94d049bb133111ebULL;
            s = z ^ ( z >> 31 );
        }
    }
    std::uint64_t next()
    {
        const std::uint64_t result = rotl( _s[1] * 5, 7 ) * 9;
        const std::uint64_t t = _s[1] << 17;
        _s[2] ^= _s[0];
        _s[3] ^= _s[1];
        _s[1] ^= _s[2];
        _s[0] ^= _s[3];
        _s[2] ^= t;
        _s[3] = rotl( _s[3], 45 );
        return result;
    }
    double uniform() { return static_cast<double>( next() >> 11 ) * 0x1.0p-53; } // [0, 1)
    double uniform( double lo, double hi ) { return lo + ( hi - lo ) * uniform(); }

    std::array<std::uint64_t, 4> state() const { return _s; }
    void setState( const std::array<std::uint64_t, 4>& s ) { _s = s; }

  private:
    static std::uint64_t rotl( std::uint64_t x, int k ) { return ( x << k ) | ( x >> ( 64 - k ) ); }
    std::array<std::uint64_t, 4> _s{};
};
} // namespace rubble

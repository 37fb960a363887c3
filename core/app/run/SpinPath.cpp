#include "SpinPath.hpp"
#include "SpinParams.hpp"

#include "core/Error.hpp"
#include "core/Units.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace rubble
{
SpinPath::SpinPath( const ThreePhase& p )
{
    if ( p.t_final_s <= p.n_rest * p.t_rest_s )
        throw InputError( "spin path: spin.time_final_s = " + std::to_string( p.t_final_s ) + " s must exceed " +
                          std::to_string( p.n_rest ) + " rests of spin.rest_s = " + std::to_string( p.t_rest_s ) +
                          " s" );
    _t = { 0.0, p.t_start_s, p.t_start_s + p.t_inter_s };
    _T = { p.T_start_h, p.T_start_h, p.T_inter_h };
    const double stage = ( p.t_final_s - p.n_rest * p.t_rest_s ) / ( p.n_rest + 1 );
    double t = _t.back();
    for ( int k = 0; k <= p.n_rest; ++k )
    {
        t += stage;
        const double T = p.T_inter_h + ( p.T_final_h - p.T_inter_h ) * double( k + 1 ) / double( p.n_rest + 1 );
        _t.push_back( t );
        _T.push_back( T );
        if ( k < p.n_rest )
        {
            t += p.t_rest_s;
            _t.push_back( t );
            _T.push_back( T );
        }
    }
}

SpinPath::SpinPath( std::vector<double> t_s, std::vector<double> T_h, const std::string& source )
    : _t( std::move( t_s ) ), _T( std::move( T_h ) )
{
    if ( _t.empty() || _t.size() != _T.size() )
        throw InputError( "spin path table '" + source + "': needs rows of 't_s,T_h'" );
    for ( std::size_t k = 0; k < _t.size(); ++k )
    {
        if ( !( _T[k] > 0 ) )
            throw InputError( "spin path table '" + source + "': row " + std::to_string( k + 1 ) +
                              " has T = " + std::to_string( _T[k] ) + " h; accepted: T > 0" );
        if ( k > 0 && !( _t[k] > _t[k - 1] ) )
            throw InputError( "spin path table '" + source + "': row " + std::to_string( k + 1 ) + " has t = " +
                              std::to_string( _t[k] ) + " s, not after the previous row; accepted: increasing times" );
    }
}

SpinPath SpinPath::fromConfig( const Config& c )
{
    const SpinParams sp = SpinParams::fromConfig( c );
    const std::string& table = sp.table_file;
    if ( !table.empty() )
    {
        std::ifstream in( table );
        if ( !in )
            throw InputError( c.sourceName() + ": spin.table_file = '" + table + "' cannot be opened" );
        std::vector<double> t, T;
        std::string line;
        std::size_t ln = 0;
        while ( std::getline( in, line ) )
        {
            ++ln;
            if ( line.find_first_not_of( " \t\r" ) == std::string::npos || line[0] == '#' )
                continue;
            std::replace( line.begin(), line.end(), ',', ' ' );
            std::istringstream is( line );
            double a, b;
            if ( !( is >> a >> b ) )
            {
                if ( t.empty() )
                    continue; // a header line
                throw InputError( table + ":" + std::to_string( ln ) + ": '" + line +
                                  "'; accepted: two numbers 't_s, T_h'" );
            }
            t.push_back( a );
            T.push_back( b );
        }
        SpinPath path( t, T, table );
        path.holdFrom( sp.hold_from_s );
        return path;
    }
    ThreePhase p;
    p.T_start_h = sp.period_start_h;
    p.T_inter_h = sp.period_inter_h;
    p.T_final_h = sp.period_final_h;
    p.t_start_s = sp.time_start_s;
    p.t_inter_s = sp.time_inter_s;
    p.t_final_s = sp.time_final_s;
    p.n_rest = sp.rests;
    p.t_rest_s = sp.rest_s;
    SpinPath path( p );
    path.holdFrom( sp.hold_from_s );
    return path;
}

double SpinPath::periodHours( double t ) const { return rawPeriodHours( _t_hold >= 0 && t > _t_hold ? _t_hold : t ); }

double SpinPath::rawPeriodHours( double t ) const
{
    if ( t <= _t.front() )
        return _T.front();
    if ( t >= _t.back() )
        return _T.back();
    const auto k = static_cast<std::size_t>( std::upper_bound( _t.begin(), _t.end(), t ) - _t.begin() );
    const double f = ( t - _t[k - 1] ) / ( _t[k] - _t[k - 1] );
    return _T[k - 1] + f * ( _T[k] - _T[k - 1] );
}

double SpinPath::omega( double t ) const { return 2.0 * units::pi / ( periodHours( t ) * units::hour_s ); }
} // namespace rubble

// The text forms of the configuration: values as TOML, what a key accepts, the closest key to a
// misspelt one, and the two references generated from the schema (`rubble config --defaults`,
// `rubble config --markdown` = docs/config.md).
#include "Config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace rubble
{
const char* configTypeName( ConfigType t )
{
    switch ( t )
    {
    case ConfigType::Float:
        return "a number";
    case ConfigType::Integer:
        return "an integer";
    case ConfigType::Boolean:
        return "true or false";
    case ConfigType::String:
        return "a string";
    case ConfigType::FloatRows:
        return "an array of rows of numbers";
    }
    return "?";
}

std::size_t editDistance( const std::string& a, const std::string& b )
{
    std::vector<std::size_t> prev( b.size() + 1 ), cur( b.size() + 1 );
    for ( std::size_t j = 0; j <= b.size(); ++j )
        prev[j] = j;
    for ( std::size_t i = 1; i <= a.size(); ++i )
    {
        cur[0] = i;
        for ( std::size_t j = 1; j <= b.size(); ++j )
            cur[j] = std::min( { prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + ( a[i - 1] == b[j - 1] ? 0 : 1 ) } );
        std::swap( prev, cur );
    }
    return prev[b.size()];
}

namespace
{
std::string formatNumber( double x )
{
    if ( std::isinf( x ) )
        return x > 0 ? "inf" : "-inf";
    std::ostringstream tmp;
    tmp << std::setprecision( 17 ) << x;
    std::string s = tmp.str();
    if ( s.find_first_of( ".eEn" ) == std::string::npos )
        s += ".0";
    return s;
}
} // namespace

std::string formatConfigValue( const ConfigValue& v )
{
    std::ostringstream os;
    std::visit(
        [&]( auto&& x )
        {
            using T = std::decay_t<decltype( x )>;
            if constexpr ( std::is_same_v<T, std::string> )
                os << toml::value<std::string>( x );
            else if constexpr ( std::is_same_v<T, bool> )
                os << ( x ? "true" : "false" );
            else if constexpr ( std::is_same_v<T, double> )
                os << formatNumber( x );
            else if constexpr ( std::is_same_v<T, FloatRows> )
            {
                os << "[";
                for ( std::size_t r = 0; r < x.size(); ++r )
                {
                    os << ( r ? ", [" : "[" );
                    for ( std::size_t c = 0; c < x[r].size(); ++c )
                        os << ( c ? ", " : "" ) << formatNumber( x[r][c] );
                    os << "]";
                }
                os << "]";
            }
            else
                os << x;
        },
        v );
    return os.str();
}

std::string ConfigKey::acceptedText() const
{
    std::ostringstream os;
    if ( type == ConfigType::String )
    {
        if ( choices.empty() )
            return "any string";
        for ( std::size_t i = 0; i < choices.size(); ++i )
            os << ( i ? ", " : "" ) << '"' << choices[i] << '"';
        return os.str();
    }
    if ( type == ConfigType::Boolean )
        return "true or false";
    auto bound = [&]( double b )
    {
        if ( std::isinf( b ) )
            return std::string( b > 0 ? "inf" : "-inf" );
        std::ostringstream t;
        t << b;
        return t.str();
    };
    if ( type == ConfigType::FloatRows )
        os << "rows of " << row_width << " numbers, each";
    else
        os << configTypeName( type );
    os << " in " << ( min_exclusive ? "(" : "[" ) << bound( min ) << ", " << bound( max )
       << ( std::isinf( max ) ? ")" : "]" );
    if ( !unit.empty() )
        os << " " << unit;
    return os.str();
}

std::string nearestConfigKey( const std::string& key )
{
    std::string best;
    std::size_t best_d = std::string::npos;
    const std::string leaf = key.substr( key.rfind( '.' ) + 1 );
    for ( const auto& k : configSchema() )
    {
        std::size_t d = editDistance( key, k.name );
        // A right leaf in the wrong section also counts as close.
        const std::string kleaf = k.name.substr( k.name.rfind( '.' ) + 1 );
        d = std::min( d, editDistance( leaf, kleaf ) + 1 );
        if ( d < best_d )
        {
            best_d = d;
            best = k.name;
        }
    }
    const std::size_t limit = std::max<std::size_t>( 2, key.size() / 3 );
    return best_d <= limit ? best : std::string();
}

std::string Config::defaultsToml()
{
    std::ostringstream os;
    os << "# rubble configuration: every key with its default. Units are in the key name or below.\n";
    std::string section;
    for ( const auto& k : configSchema() )
    {
        const auto dot = k.name.find( '.' );
        const std::string s = k.name.substr( 0, dot );
        if ( s != section )
        {
            os << "\n[" << s << "]\n";
            section = s;
        }
        os << "# " << k.doc << "\n#   accepted: " << k.acceptedText() << "\n";
        os << k.name.substr( dot + 1 ) << " = " << formatConfigValue( k.default_value ) << "\n";
    }
    return os.str();
}

std::string Config::markdownReference()
{
    std::ostringstream os;
    os << "# Configuration reference\n\n"
       << "Generated by `rubble config --markdown` from the schema (each section declared beside the code "
       << "that reads it: `core/app/run/*Keys.cpp`, `core/app/pile/BuildKeys.cpp`); do not edit by hand "
       << "(a test checks that this file matches the schema).\n\n"
       << "| key | default | unit | accepted | meaning |\n|---|---|---|---|---|\n";
    for ( const auto& k : configSchema() )
        os << "| `" << k.name << "` | `" << formatConfigValue( k.default_value ) << "` | "
           << ( k.unit.empty() ? "–" : k.unit ) << " | " << k.acceptedText() << " | " << k.doc << " |\n";
    return os.str();
}
} // namespace rubble

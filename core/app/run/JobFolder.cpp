#include "JobFolder.hpp"

#include "RunFolder.hpp"

#include "core/Config.hpp"
#include "core/Hdf5File.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace rubble
{
namespace
{
std::string readText( const std::string& path )
{
    std::ifstream in( path );
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::set<std::string> keyLines( const std::string& toml )
{
    const auto lines = resolvedKeyLines( toml );
    return { lines.begin(), lines.end() };
}

std::string keyOf( const std::string& line ) { return line.substr( 0, line.find( " =" ) ); }
} // namespace

JobFolder::JobFolder( std::string dir, JobFiles files ) : _dir( std::move( dir ) ), _files( files ) {}

bool JobFolder::done() const { return _files.done && fs::exists( fs::path( _dir ) / _files.done ); }

std::string JobFolder::doneText() const
{
    if ( !_files.done )
        return {};
    std::ifstream in( ( fs::path( _dir ) / _files.done ).string() );
    std::string line;
    std::getline( in, line );
    return line;
}

void JobFolder::markDone( const std::string& text ) const
{
    if ( !_files.done )
        throw std::logic_error( "JobFolder::markDone: '" + _dir + "' has no done marker" );
    writeTextFileAtomic( ( fs::path( _dir ) / _files.done ).string(), text + "\n" );
}

std::string JobFolder::configPath() const { return ( fs::path( _dir ) / _files.config ).string(); }

bool JobFolder::ranOtherConfig( const std::string& config_text, bool exact ) const
{
    const std::string conf = configPath();
    if ( !fs::exists( conf ) )
        return false;
    const std::string was = readText( conf );
    return exact ? was != config_text : !sameJobConfig( was, config_text );
}

std::vector<ConfigDifference> JobFolder::configDifferences( const std::string& config_text ) const
{
    const std::string conf = configPath();
    return fs::exists( conf ) ? jobConfigDifferences( readText( conf ), config_text ) : std::vector<ConfigDifference>{};
}

void JobFolder::writeConfig( const std::string& config_text ) const
{
    writeTextFileAtomic( configPath(), config_text );
}

bool sameJobConfig( const std::string& was, const std::string& now )
{
    if ( was == now )
        return true;
    static const std::set<std::string> defaults = keyLines( Config::fromString( "", "<defaults>" ).resolvedToml() );
    const std::set<std::string> a = keyLines( was ), b = keyLines( now );
    auto keys = []( const std::set<std::string>& lines )
    {
        std::set<std::string> k;
        for ( const auto& l : lines )
            k.insert( keyOf( l ) );
        return k;
    };
    const std::set<std::string> ka = keys( a ), kb = keys( b );
    for ( const auto& l : b )
        if ( !a.count( l ) && ( ka.count( keyOf( l ) ) || !defaults.count( l ) ) )
            return false;
    for ( const auto& l : a )
        if ( !b.count( l ) && ( kb.count( keyOf( l ) ) || !defaults.count( l ) ) )
            return false;
    return true;
}

std::string ConfigDifference::text() const
{
    auto shown = []( const std::string& v, bool is_default ) {
        return v.empty() ? std::string( "(none)" ) : is_default ? v + " (default)" : v;
    };
    return key + " = " + shown( was, was_default ) + " -> " + shown( now, now_default );
}

std::vector<ConfigDifference> jobConfigDifferences( const std::string& was, const std::string& now )
{
    auto values = []( const std::string& toml )
    {
        std::map<std::string, std::string> v;
        for ( const auto& l : resolvedKeyLines( toml ) )
        {
            const auto eq = l.find( " = " );
            if ( eq != std::string::npos )
                v[l.substr( 0, eq )] = l.substr( eq + 3 );
        }
        return v;
    };
    static const std::map<std::string, std::string> defaults =
        values( Config::fromString( "", "<defaults>" ).resolvedToml() );
    const auto a = values( was ), b = values( now );
    // The value on one side, or the default where that side lacks the key.
    auto valueIn = [&]( const std::map<std::string, std::string>& side, const std::string& key, bool& is_default )
    {
        is_default = false;
        if ( const auto it = side.find( key ); it != side.end() )
            return it->second;
        const auto d = defaults.find( key );
        is_default = d != defaults.end();
        return is_default ? d->second : std::string();
    };
    std::set<std::string> keys;
    for ( const auto& [k, v] : a )
        keys.insert( k );
    for ( const auto& [k, v] : b )
        keys.insert( k );
    std::vector<ConfigDifference> out;
    for ( const auto& k : keys )
    {
        ConfigDifference d;
        d.key = k;
        d.was = valueIn( a, k, d.was_default );
        d.now = valueIn( b, k, d.now_default );
        if ( d.was != d.now )
            out.push_back( d );
    }
    return out;
}
} // namespace rubble

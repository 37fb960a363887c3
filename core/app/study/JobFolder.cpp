#include "JobFolder.hpp"

#include "core/Config.hpp"
#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/app/run/RunFolder.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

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

bool jobFolderDone( const std::string& dir ) { return fs::exists( fs::path( dir ) / "job.done" ); }

void markJobFolderDone( const std::string& dir, const std::string& id )
{
    writeTextFileAtomic( ( fs::path( dir ) / "job.done" ).string(), id + "\n" );
}

bool jobFolderRanOtherConfig( const std::string& dir, const std::string& config_toml )
{
    const std::string conf = ( fs::path( dir ) / "job.toml" ).string();
    return fs::exists( conf ) && !sameJobConfig( readText( conf ), config_toml );
}

void writeJobConfig( const std::string& dir, const std::string& config_toml )
{
    writeTextFileAtomic( ( fs::path( dir ) / "job.toml" ).string(), config_toml );
}

void refuseChangedJobFolder( const std::string& id, const std::string& dir )
{
    throw InputError( "study job " + id + " in '" + dir +
                      "' ran with another configuration than the study file now gives (the study file or its "
                      "base changed since; compare its job.toml): remove that folder to rerun the job, or restore "
                      "the study" );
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
} // namespace rubble

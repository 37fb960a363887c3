#include "RunFolder.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace rubble
{
std::string stepName( const std::string& dir, const char* prefix, std::uint64_t step )
{
    char buf[64];
    std::snprintf( buf, sizeof buf, "%s_%010llu.h5", prefix, static_cast<unsigned long long>( step ) );
    return ( fs::path( dir ) / buf ).string();
}

std::vector<std::pair<std::uint64_t, std::string>> stepFiles( const std::string& dir, const std::string& prefix )
{
    std::vector<std::pair<std::uint64_t, std::string>> out;
    std::error_code ec;
    if ( !fs::is_directory( dir, ec ) )
        return out;
    for ( const auto& e : fs::directory_iterator( dir ) )
    {
        const std::string name = e.path().filename().string();
        if ( name.rfind( prefix + "_", 0 ) != 0 || e.path().extension() != ".h5" )
            continue;
        const std::string digits = name.substr( prefix.size() + 1, name.size() - prefix.size() - 4 );
        if ( digits.empty() || digits.find_first_not_of( "0123456789" ) != std::string::npos )
            continue;
        out.emplace_back( std::stoull( digits ), e.path().string() );
    }
    std::sort( out.begin(), out.end() );
    return out;
}

std::string latestCheckpoint( const std::string& dir )
{
    const auto files = stepFiles( dir, "checkpoint" );
    return files.empty() ? std::string() : files.back().second;
}

std::vector<std::string> resolvedKeyLines( const std::string& t )
{
    std::vector<std::string> out;
    std::istringstream in( t );
    std::string section, line;
    while ( std::getline( in, line ) )
    {
        if ( line.empty() || line[0] == '#' )
            continue;
        if ( line[0] == '[' )
            section = line.substr( 1, line.size() - 2 );
        else
            out.push_back( section + "." + line );
    }
    return out;
}

std::vector<std::string> changedKeys( const std::string& a, const std::string& b )
{
    const auto la = resolvedKeyLines( a ), lb = resolvedKeyLines( b );
    std::vector<std::string> changed;
    for ( const auto& l : lb )
        if ( std::find( la.begin(), la.end(), l ) == la.end() )
            changed.push_back( l.substr( 0, l.find( " =" ) ) );
    return changed;
}

void clearEarlierRun( const std::string& dir, bool overwrite, bool resume_latest )
{
    // Never overwrite an earlier run silently: one with a checkpoint, or one killed before its
    // first (snapshots, diagnostics). --resume of the latter starts it again.
    const std::string checkpoint = latestCheckpoint( dir );
    const auto snaps = stepFiles( dir, "snap" );
    const std::string earlier = !checkpoint.empty() ? checkpoint : snaps.empty() ? "" : snaps.back().second;
    if ( !earlier.empty() && !overwrite && !resume_latest )
        throw InputError( "output directory '" + dir + "' holds an earlier run ('" + earlier +
                          "'): resume it with --resume, choose another output.dir (or --output-dir), or pass "
                          "--overwrite to replace it" );
    if ( !earlier.empty() && resume_latest && checkpoint.empty() )
        std::fprintf( stderr,
                      "rubble: note: no checkpoint in '%s' (the run stopped before its first): starting "
                      "it again\n",
                      dir.c_str() );
    for ( const char* prefix : { "snap", "checkpoint", "failed" } )
        for ( const auto& [s, f] : stepFiles( dir, prefix ) )
        {
            fs::remove( f );
            fs::remove( fs::path( f ).replace_extension( ".xmf" ) );
        }
}

void removeStaleTemporaries( const std::string& dir )
{
    std::error_code ec;
    for ( const auto& e : fs::directory_iterator( dir, ec ) )
    {
        const std::string name = e.path().filename().string();
        const auto at = name.rfind( ".tmp." );
        if ( at != std::string::npos && at + 5 < name.size() &&
             name.find_first_not_of( "0123456789", at + 5 ) == std::string::npos )
        {
            std::fprintf( stderr, "rubble: note: removing '%s' (left by a killed run)\n", e.path().c_str() );
            fs::remove( e.path(), ec );
        }
    }
}

void keepNewestCheckpoints( const std::string& dir, std::size_t keep )
{
    auto files = stepFiles( dir, "checkpoint" );
    for ( std::size_t k = 0; k + keep < files.size(); ++k )
    {
        fs::remove( files[k].second );
        fs::remove( fs::path( files[k].second ).replace_extension( ".xmf" ) );
    }
}

SnapshotData readCheckpointToResume( const std::string& path, const std::string& resolved_toml )
{
    SnapshotData data = readSnapshot( path, /*require_checkpoint=*/true );
    try
    {
        validateParticles( data.particles, path );
    }
    catch ( const InputError& e ) // a checkpoint's particles are not user input: a damaged file
    {
        throw IoError( std::string( "damaged checkpoint: " ) + e.what() );
    }
    const auto changed = changedKeys( data.meta.config_toml, resolved_toml );
    if ( !changed.empty() )
    {
        std::string list;
        for ( const auto& k : changed )
            list += " " + k;
        std::fprintf( stderr, "rubble: note: restarting from '%s' with changed keys:%s\n", path.c_str(), list.c_str() );
    }
    return data;
}

std::vector<XdmfEntry> snapshotsUpTo( const std::string& dir, std::uint64_t step, bool& final_snapshot )
{
    std::vector<XdmfEntry> out;
    final_snapshot = false;
    for ( const auto& [s, f] : stepFiles( dir, "snap" ) )
    {
        if ( s > step )
            fs::remove( f );
        else
            out.push_back( xdmfEntryFor( f ) );
        if ( s == step )
            final_snapshot = true;
    }
    return out;
}

void resumeFromNewestReadable( const std::string& dir, const std::function<void( const std::string& )>& restart )
{
    const auto files = stepFiles( dir, "checkpoint" );
    std::string failures;
    for ( auto it = files.rbegin(); it != files.rend(); ++it )
    {
        try
        {
            restart( it->second );
            if ( !failures.empty() )
                std::fprintf( stderr,
                              "rubble: note: resumed from the older checkpoint '%s'; newer ones could not be read:%s\n",
                              it->second.c_str(), failures.c_str() );
            return;
        }
        catch ( const IoError& e )
        {
            failures += "\n  " + it->second + ": " + e.what();
        }
    }
    throw IoError( "no checkpoint in '" + dir + "' can be read:" + failures +
                   "\n(remove them, or run with --overwrite to start again)" );
}
} // namespace rubble

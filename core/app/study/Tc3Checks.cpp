#include "Tc3Checks.hpp"

#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/app/run/RunParams.hpp"

#include <algorithm>
#include <cstdio>

namespace rubble
{
namespace
{
// A number as TOML text that reads back to the same double.
std::string number( double v ) { return formatConfigValue( ConfigValue( v ) ); }

std::string hours( double h )
{
    char buf[32];
    std::snprintf( buf, sizeof buf, "%.4f h", h );
    return buf;
}
} // namespace

const std::vector<std::string>& tc3CheckVariants()
{
    static const std::vector<std::string> v = { "dt2", "an2", "long", "long2" };
    return v;
}

std::string tc3CheckMeaning( const std::string& variant )
{
    if ( variant == "dt2" )
        return "time step / 2";
    if ( variant == "an2" )
        return "analysis interval / 2";
    if ( variant == "long" )
        return "hold x 1.5";
    if ( variant == "long2" )
        return "hold x 2";
    return "?";
}

std::string tc3CheckAccepted()
{
    std::string accepted;
    for ( const auto& name : tc3CheckVariants() )
        accepted += ( accepted.empty() ? "\"" : ", \"" ) + name + "\" (" + tc3CheckMeaning( name ) + ")";
    return accepted;
}

std::string checkName( const std::string& variant, double mark_h )
{
    char buf[64];
    std::snprintf( buf, sizeof buf, "check_%s_T%.4fh", variant.c_str(), mark_h );
    return buf;
}

void applyTc3Check( const std::string& variant, Config& hold, const std::string& branch_file, double hold_from_s,
                    double hold_s )
{
    if ( variant == "dt2" )
    {
        // The branch checkpoint's own step (the spin-up's, chosen by its force field when run.dt_s = 0).
        Hdf5File f( branch_file, Hdf5File::Mode::Read );
        const double dt = f.readAttribute<double>( "/header", "dt_s" );
        if ( !( dt > 0 ) )
            throw InputError( branch_file + ": /header dt_s = " + number( dt ) +
                              ": a branch checkpoint needs a positive time step for the dt2 check" );
        hold.set( "run.dt_s=" + number( dt / 2 ) );
    }
    else if ( variant == "an2" )
    {
        // Twice the analysed rows: the analysis runs at the diagnostics rows only (RunDriver), so
        // their interval is lowered to the new analysis interval when it is longer.
        const double every = AnalysisParams::fromConfig( hold ).interval_s / 2;
        hold.set( "analysis.interval_s=" + number( every ) );
        if ( OutputParams::fromConfig( hold ).diagnostics_interval_s > every )
            hold.set( "output.diagnostics_interval_s=" + number( every ) );
    }
    else if ( variant == "long" || variant == "long2" )
        hold.set( "run.t_end_s=" + number( hold_from_s + ( variant == "long" ? 1.5 : 2.0 ) * hold_s ) );
    else
        throw InputError( "convergence check '" + variant + "': unknown; accepted: " + tc3CheckAccepted() );
}

int nextCheckMark( const std::map<int, int>& verdicts, int marks, int max_marks )
{
    if ( verdicts.empty() || static_cast<int>( verdicts.size() ) >= max_marks )
        return -1;
    int creeping = -1;
    for ( const auto& [idx, v] : verdicts )
        if ( v > kStable )
            creeping = idx;
    if ( creeping < 0 ) // stable at every mark held: the boundary lies lower
    {
        const int below = verdicts.begin()->first - 1;
        return below >= 0 ? below : -1;
    }
    const int above = creeping + 1;
    return above < marks && verdicts.count( above ) == 0 ? above : -1;
}

std::string tc3CheckSummary( const std::vector<Tc3Check>& checks )
{
    if ( checks.empty() )
        return "";
    const auto done = static_cast<std::size_t>(
        std::count_if( checks.begin(), checks.end(), []( const Tc3Check& c ) { return c.done; } ) );
    if ( done < checks.size() )
        return "running (" + std::to_string( done ) + " of " + std::to_string( checks.size() ) + " done)";
    std::string same, differ;
    for ( const auto& v : tc3CheckVariants() )
    {
        std::vector<const Tc3Check*> mine;
        for ( const auto& c : checks )
            if ( c.variant == v )
                mine.push_back( &c );
        if ( mine.empty() )
            continue;
        std::sort( mine.begin(), mine.end(),
                   []( const Tc3Check* a, const Tc3Check* b ) { return a->mark_h < b->mark_h; } );
        // The flipped marks, then the bound the check's verdicts give: the mark above its highest
        // creeping one when that is held (nextCheckMark followed the boundary there), else one side.
        std::string what;
        const Tc3Check *creeping = nullptr, *search_tc3 = nullptr;
        bool stable_below_creep = false;
        for ( const Tc3Check* c : mine )
        {
            if ( !c->search_creeping && !search_tc3 )
                search_tc3 = c;
            if ( c->result.creeping )
                creeping = c;
            if ( c->agrees() )
                continue;
            what +=
                ( what.empty() ? "" : ", " ) + hours( c->mark_h ) + ( c->result.creeping ? " creeping" : " stable" );
            what += std::string( " (search: " ) + ( c->search_creeping ? "creeping" : "stable" ) + ")";
        }
        if ( what.empty() )
        {
            same += ( same.empty() ? "" : " " ) + v;
            continue;
        }
        for ( const Tc3Check* c : mine )
            stable_below_creep =
                stable_below_creep || ( creeping && !c->result.creeping && c->mark_h < creeping->mark_h );
        std::string bound;
        if ( !creeping )
            bound = "T_c3 <= " + hours( mine.front()->mark_h );
        else if ( creeping != mine.back() )
        {
            const Tc3Check* above = *( std::find( mine.begin(), mine.end(), creeping ) + 1 );
            bound = "T_c3 " + hours( above->mark_h ) +
                    ( search_tc3 ? " (search: " + hours( search_tc3->mark_h ) + ")" : std::string() );
        }
        else
            bound = "T_c3 > " + hours( creeping->mark_h );
        if ( stable_below_creep )
            bound += "; a stable mark below a creeping one: not monotone";
        differ += ( differ.empty() ? "" : "; " ) + v + ": " + what + ": " + bound;
    }
    std::string out = same.empty() ? "" : same + ": same verdicts";
    if ( !differ.empty() )
        out += ( out.empty() ? "" : "; " ) + differ;
    return out;
}
} // namespace rubble

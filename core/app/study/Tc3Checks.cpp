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
    static const std::vector<std::string> v = { "dt2", "an2", "long" };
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
    return "?";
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
    else if ( variant == "long" )
        hold.set( "run.t_end_s=" + number( hold_from_s + 1.5 * hold_s ) );
    else
        throw InputError( "convergence check '" + variant + "': accepted: dt2, an2, long" );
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
        bool asked = false, agrees = true, crept_at_tc3 = false;
        int flips = 0;
        std::string what;
        for ( const auto& c : checks )
        {
            if ( c.variant != v )
                continue;
            asked = true;
            if ( c.agrees() )
                continue;
            agrees = false;
            ++flips;
            crept_at_tc3 = crept_at_tc3 || c.result.creeping;
            // Stable where the search crept: the boundary lies lower (T_c3 <= this mark); creeping
            // where it held: T_c3 is above this mark.
            what += ( what.empty() ? "" : ", " ) + hours( c.mark_h ) + ( c.result.creeping ? " creeping" : " stable" ) +
                    " (search: " + ( c.search_creeping ? "creeping" : "stable" ) + "), T_c3 " +
                    ( c.result.creeping ? "> " : "<= " ) + hours( c.mark_h );
        }
        if ( !asked )
            continue;
        // Both marks flipped (the T_c3 mark creeps, the shorter one holds): the refined verdicts are
        // not monotone across these two marks either, so they do not say which way the boundary moves.
        if ( flips == 2 && crept_at_tc3 )
            what += "; both verdicts flip: not resolved to one search step";
        if ( agrees )
            same += ( same.empty() ? "" : " " ) + v;
        else
            differ += ( differ.empty() ? "" : "; " ) + v + ": " + what;
    }
    std::string out = same.empty() ? "" : same + ": same verdicts";
    if ( !differ.empty() )
        out += ( out.empty() ? "" : "; " ) + differ;
    return out;
}
} // namespace rubble

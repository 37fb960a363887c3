#include "Subcommand.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace rubble
{
CLI::Validator notEmptyName()
{
    return CLI::Validator(
        []( std::string& v )
        { return v.empty() ? std::string( "an empty name: give a path (omit the option for its default)" ) : ""; },
        "" );
}

CLI::Validator finiteIn( double lo, double hi, bool zero_ok )
{
    return CLI::Validator(
        [=]( std::string& text ) -> std::string
        {
            char* end = nullptr;
            const double v = std::strtod( text.c_str(), &end );
            if ( text.empty() || *end != '\0' || !std::isfinite( v ) ||
                 !( ( zero_ok && v == 0.0 ) || ( v >= lo && v <= hi ) ) )
            {
                char msg[128];
                std::snprintf( msg, sizeof msg, "accepted: %sa number in [%g, %g]", zero_ok ? "0 or " : "", lo, hi );
                return msg;
            }
            return "";
        },
        "FINITE" );
}
} // namespace rubble

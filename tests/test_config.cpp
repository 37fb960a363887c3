// Configuration: every error names the file, line, key, value and what is accepted (one test per message).
#include "core/Config.hpp"
#include "core/Error.hpp"

#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace rubble;

namespace
{
using test::errorOf;
} // namespace

TEST( Config, DefaultsCoverEverySchemaKey )
{
    Config c;
    EXPECT_DOUBLE_EQ( c.getFloat( "run.t_end_s" ), 2000.0 );
    EXPECT_EQ( c.getString( "initial.kind" ), "cloud" );
    EXPECT_EQ( c.getInt( "initial.n_particles" ), 2000 );
    for ( const auto& k : configSchema() )
    {
        EXPECT_FALSE( k.doc.empty() ) << k.name << " is undocumented";
        EXPECT_NE( k.name.find( '.' ), std::string::npos ) << k.name << " has no section";
    }
}

TEST( Config, TheSchemaIsComposedOfEveryFloorsSectionsOnceEach )
{
    // The sections live beside their readers (core/app/run/*Keys.cpp, core/app/pile/BuildKeys.cpp);
    // the composition keeps docs/config.md's section order and refuses a key declared twice.
    std::vector<std::string> sections;
    for ( const auto& k : configSchema() )
    {
        const std::string s = k.name.substr( 0, k.name.find( '.' ) );
        if ( sections.empty() || sections.back() != s )
            sections.push_back( s );
    }
    EXPECT_EQ( sections, ( std::vector<std::string>{ "run", "initial", "gravity", "contact", "walls", "spin",
                                                     "analysis", "build", "output", "safety" } ) );
    std::vector<ConfigKey> twice = configSchema();
    twice.push_back( twice.front() );
    const std::vector<ConfigKey> before = configSchema();
    try
    {
        setConfigSchema( twice );
        ADD_FAILURE() << "a key declared twice was accepted";
    }
    catch ( const std::logic_error& e )
    {
        EXPECT_NE( std::string( e.what() ).find( "'run.t_end_s' is declared twice" ), std::string::npos ) << e.what();
    }
    EXPECT_EQ( configSchema().size(), before.size() ); // the installed schema is kept
}

TEST( Config, ParsesValuesAndAcceptsIntegersForFloats )
{
    Config c = Config::fromString( "[run]\nt_end_s = 100\ndt_s = 0.5\n[initial]\nkind = \"cloud\"\n", "a.toml" );
    EXPECT_DOUBLE_EQ( c.getFloat( "run.t_end_s" ), 100.0 );
    EXPECT_DOUBLE_EQ( c.getFloat( "run.dt_s" ), 0.5 );
    EXPECT_TRUE( c.isSet( "run.dt_s" ) );
    EXPECT_FALSE( c.isSet( "run.seed" ) );
}

TEST( Config, TypoSuggestsNearestKey )
{
    const auto msg = errorOf( [] { Config::fromString( "[run]\nt_end_s = 1\ndt = 0.5\n", "typo.toml" ); } );
    EXPECT_NE( msg.find( "typo.toml:3" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "unknown key 'run.dt'" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "did you mean 'run.dt_s'" ), std::string::npos ) << msg;
    const auto sec = errorOf( [] { Config::fromString( "[ouptut]\ndir = \"x\"\n", "sec.toml" ); } );
    EXPECT_NE( sec.find( "unknown section [ouptut]; did you mean [output]?" ), std::string::npos ) << sec;
}

TEST( Config, WrongTypeNamesKeyValueAndAccepted )
{
    const auto msg = errorOf( [] { Config::fromString( "[run]\ndt_s = \"fast\"\n", "type.toml" ); } );
    EXPECT_NE( msg.find( "type.toml:2" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "'run.dt_s' must be a number" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "\"fast\"" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "accepted: a number in [0, inf) s" ), std::string::npos ) << msg;
    const auto i = errorOf( [] { Config::fromString( "[initial]\nn_particles = 2.5\n", "int.toml" ); } );
    EXPECT_NE( i.find( "must be an integer" ), std::string::npos ) << i;
}

TEST( Config, OutOfRangeNamesRange )
{
    const auto msg = errorOf( [] { Config::fromString( "[run]\nt_end_s = -5\n", "range.toml" ); } );
    EXPECT_NE( msg.find( "range.toml:2" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "'run.t_end_s' = -5 is out of range" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "(0, inf) s" ), std::string::npos ) << msg;
    const auto choice = errorOf( [] { Config::fromString( "[gravity]\nmethod = \"fmm\"\n", "c.toml" ); } );
    EXPECT_NE( choice.find( "accepted: \"tree\", \"direct\", \"none\"" ), std::string::npos ) << choice;
}

TEST( Config, MissingFileIsClear )
{
    const auto msg = errorOf( [] { Config::fromFile( "/nonexistent/run.toml" ); } );
    EXPECT_NE( msg.find( "cannot open configuration file '/nonexistent/run.toml'" ), std::string::npos ) << msg;
}

TEST( Config, DuplicateKeyIsASyntaxErrorWithLine )
{
    const auto msg = errorOf( [] { Config::fromString( "[run]\ndt_s = 1\ndt_s = 2\n", "dup.toml" ); } );
    EXPECT_NE( msg.find( "dup.toml:3" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "dt_s" ), std::string::npos ) << msg;
}

TEST( Config, ResolvedTomlRoundTrips )
{
    Config c = Config::fromString( "[run]\ndt_s = 0.1\n[output]\ndir = \"out dir\"\n", "r.toml" );
    c.set( "initial.n_particles=77" );
    c.set( "output.dir=elsewhere" );
    const Config back = Config::fromString( c.resolvedToml(), "resolved" );
    EXPECT_EQ( back.resolvedToml().substr( back.resolvedToml().find( '\n' ) ),
               c.resolvedToml().substr( c.resolvedToml().find( '\n' ) ) );
    EXPECT_EQ( back.getInt( "initial.n_particles" ), 77 );
    EXPECT_EQ( back.getString( "output.dir" ), "elsewhere" );
    // Defaults file is itself valid input.
    EXPECT_NO_THROW( Config::fromString( Config::defaultsToml(), "defaults" ) );
}

TEST( Config, CommandLineOverrideIsValidated )
{
    Config c;
    const auto msg = errorOf( [&] { c.set( "run.t_end_s=abc" ); } );
    EXPECT_NE( msg.find( "run.t_end_s" ), std::string::npos ) << msg;
    const auto eq = errorOf( [&] { c.set( "run.t_end_s" ); } );
    EXPECT_NE( eq.find( "section.key=value" ), std::string::npos ) << eq;
}

TEST( Config, RowsOfNumbersParseRoundTripAndNameTheBadRow )
{
    Config c = Config::fromString(
        "[walls]\nkind = \"planes\"\nplanes = [[0, 0, -1.5, 0, 0, 1], [2, 0, 0, -1, 0, 0]]\n", "rows.toml" );
    const FloatRows& rows = c.getFloatRows( "walls.planes" );
    ASSERT_EQ( rows.size(), 2u );
    EXPECT_EQ( rows[0][2], -1.5 );
    EXPECT_EQ( rows[1][3], -1.0 );
    EXPECT_TRUE( Config().getFloatRows( "walls.planes" ).empty() );
    const Config back = Config::fromString( c.resolvedToml(), "resolved" );
    EXPECT_EQ( back.getFloatRows( "walls.planes" ), rows );
    c.set( "walls.planes=[[1, 2, 3, 0, 1, 0]]" );
    ASSERT_EQ( c.getFloatRows( "walls.planes" ).size(), 1u );
    EXPECT_EQ( c.getFloatRows( "walls.planes" )[0][1], 2.0 );

    const auto width = errorOf( [] { Config::fromString( "[walls]\nplanes = [[0, 0, 0, 1]]\n", "w.toml" ); } );
    EXPECT_NE( width.find( "w.toml:2" ), std::string::npos ) << width;
    EXPECT_NE( width.find( "'walls.planes', row 1 must be 6 numbers" ), std::string::npos ) << width;
    const auto entry = errorOf(
        [] { Config::fromString( "[walls]\nplanes = [[0, 0, 0, 0, 0, 1], [0, 0, 0, 0, \"up\", 1]]\n", "e.toml" ); } );
    EXPECT_NE( entry.find( "row 2, entry 5 must be a number, got \"up\"" ), std::string::npos ) << entry;
    const auto flat = errorOf( [] { Config::fromString( "[walls]\nplanes = 3\n", "f.toml" ); } );
    EXPECT_NE( flat.find( "must be an array of rows of numbers" ), std::string::npos ) << flat;
    const auto nan = errorOf( [] { Config::fromString( "[walls]\nplanes = [[0, 0, nan, 0, 0, 1]]\n", "n.toml" ); } );
    EXPECT_NE( nan.find( "row 1, entry 3 = nan is out of range" ), std::string::npos ) << nan;
}

// Found by tests/fuzz/fuzz_config.cpp: inputs on which toml++ 3.3 breaks its own preconditions
// (an assertion, or undefined behaviour in a release build) are refused first, with the line.
TEST( Config, FuzzFoundHeadersAndNonAsciiAreClearErrors )
{
    for ( const char* bad : { "[&\n", "[[[1]]]\n", "[[=\n", "[run]\nt_end_s = 1\n[ ]\n" } )
    {
        const auto msg = errorOf( [&] { Config::fromString( bad, "fuzz.toml" ); } );
        EXPECT_NE( msg.find( "fuzz.toml:" ), std::string::npos ) << bad;
        EXPECT_NE( msg.find( "a table header must start with a key name" ), std::string::npos ) << msg;
    }
    // (a quote inside a number: toml++ reads the string's characters as the number's.)
    const auto quote = errorOf( [] { Config::fromString( "[output]\ndir =2\"x\xd2\x95\"\n", "q.toml" ); } );
    EXPECT_NE( quote.find( "q.toml:2: TOML syntax error: a quote after '2'" ), std::string::npos ) << quote;
    const auto nul = errorOf( [] { Config::fromString( std::string( "a = [[0\0\0]]\n", 12 ), "n.toml" ); } );
    EXPECT_NE( nul.find( "n.toml:1: TOML syntax error: control character 0" ), std::string::npos ) << nul;
    const auto in_comment = errorOf( [] { Config::fromString( std::string( "a = [[[ # \0\n]]]\n", 17 ), "c.toml" ); } );
    EXPECT_NE( in_comment.find( "c.toml:1: TOML syntax error: control character 0" ), std::string::npos ) << in_comment;
    // (a '}' where an array expects a value: toml++ parses a value at a terminator.)
    for ( const auto& [bad, at] : { std::pair{ "a = [}\n", "b.toml:1:" }, std::pair{ "a = [1,\n}\n", "b.toml:2:" },
                                    std::pair{ "a = {b = [}]}\n", "b.toml:1:" } } )
    {
        const auto closer = errorOf( [&] { Config::fromString( bad, "b.toml" ); } );
        EXPECT_NE( closer.find( std::string( at ) + " TOML syntax error: '}' closes an array" ), std::string::npos )
            << closer;
    }
    // (a quote after a number's '.': "28.\"output\"", the fuzzer's seed of a new config file.)
    const auto dot = errorOf( [] { Config::fromString( "[build]\nradius_max_m = 28.\"o\xd1\x8e\"\n", "d.toml" ); } );
    EXPECT_NE( dot.find( "d.toml:2: TOML syntax error: a quote after '.'" ), std::string::npos ) << dot;
    const Config dotted = Config::fromString( "run.\"t_end_s\" = 7.0\n", "dk.toml" ); // a dotted key stays valid
    EXPECT_EQ( dotted.getFloat( "run.t_end_s" ), 7.0 );
    const auto nested = errorOf( [] { Config::fromString( "a = [ {b = 1}, {c = [1, [2]]} ]\n", "v.toml" ); } );
    EXPECT_EQ( nested.find( "syntax error" ), std::string::npos ) << nested; // valid TOML (an unknown key)
    const auto msg = errorOf( [] { Config::fromString( "[run]\nt_end_s = 1\xd2\x91\n", "u.toml" ); } );
    EXPECT_NE( msg.find( "u.toml:2: TOML syntax error: a character outside ASCII" ), std::string::npos ) << msg;
    // ... and what is valid stays valid: non-ASCII in strings and comments, headers with spaces
    // and quoted names.
    const Config ok = Config::fromString( "# \xd0\x96 comment\n[ output ]\ndir = \"out/\xd0\x96\"\n[\"run\"]\n"
                                          "t_end_s = 5.0\n",
                                          "ok.toml" );
    EXPECT_EQ( ok.getString( "output.dir" ), "out/\xd0\x96" );
    EXPECT_EQ( ok.getFloat( "run.t_end_s" ), 5.0 );
}

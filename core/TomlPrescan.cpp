#include "TomlPrescan.hpp"

#include "Error.hpp"

#include <cctype>
#include <string>

namespace rubble
{
void refuseTomlParserTraps( const std::string& text, const std::string& source )
{
    std::string open;       // brackets and braces open in a value, innermost last
    std::string in_string;  // the open string's delimiter: one or three quotes
    bool line_start = true; // only whitespace so far on this line
    bool key_pos = true;    // where a key may stand (a line start, after '{' or an inline table's ',')
    char last = '\n';       // the last character outside strings, comments and whitespace
    long line = 1;
    // Control characters are not TOML anywhere, comments included (a NUL in nested arrays broke
    // toml++'s parse_value precondition).
    long at_line = 1;
    for ( const char ch : text )
    {
        const auto code = static_cast<unsigned char>( ch );
        at_line += ch == '\n';
        if ( ( code < 0x20 && ch != '\t' && ch != '\n' && ch != '\r' ) || code == 0x7f )
            throw InputError( source + ":" + std::to_string( at_line ) + ": TOML syntax error: control character " +
                              std::to_string( int( code ) ) +
                              " (only tab, line feed and carriage return are allowed)" );
    }
    for ( std::size_t i = 0; i < text.size(); ++i )
    {
        const char ch = text[i];
        if ( ch == '\n' )
        {
            ++line;
            line_start = true;
            key_pos = key_pos || open.empty();
            if ( in_string.size() == 1 )
                in_string.clear(); // a one-line string does not go on (toml++ reports it)
            continue;
        }
        if ( !in_string.empty() )
        {
            if ( ch == '\\' && in_string[0] == '"' )
                ++i;
            else if ( text.compare( i, in_string.size(), in_string ) == 0 )
            {
                i += in_string.size() - 1;
                in_string.clear();
            }
            continue;
        }
        if ( ch == '#' )
        {
            while ( i + 1 < text.size() && text[i + 1] != '\n' )
                ++i;
            continue;
        }
        if ( ch == '"' || ch == '\'' )
        {
            // A string starts a key or a value: after a line start, '=', '[', ',', '{' or '.'
            // (anything else is invalid TOML, and toml++ would read the quote as part of a value).
            // A '.' joins the parts of a dotted key only: "x = 28.\"a\"" reads the string into the
            // number (a fuzz finding, like the other quotes after value characters).
            if ( !line_start && last != '=' && last != '[' && last != ',' && last != '{' &&
                 !( last == '.' && key_pos ) )
                throw InputError( source + ":" + std::to_string( line ) + ": TOML syntax error: a quote after '" +
                                  std::string( 1, last ) + "' (a string starts a key or a value)" );
            in_string = text.compare( i, 3, std::string( 3, ch ) ) == 0 ? std::string( 3, ch ) : std::string( 1, ch );
            i += in_string.size() - 1;
            line_start = false;
            last = ch;
            continue;
        }
        if ( static_cast<unsigned char>( ch ) >= 0x80 )
            throw InputError( source + ":" + std::to_string( line ) +
                              ": TOML syntax error: a character outside ASCII outside a string or a comment (keys "
                              "and values other than strings are ASCII)" );
        if ( ch == '[' && line_start && open.empty() )
        {
            std::size_t k = i + 1;
            if ( k < text.size() && text[k] == '[' )
                ++k;
            while ( k < text.size() && ( text[k] == ' ' || text[k] == '\t' ) )
                ++k;
            const char next = k < text.size() ? text[k] : '\0';
            if ( !( std::isalnum( static_cast<unsigned char>( next ) ) || next == '_' || next == '-' || next == '"' ||
                    next == '\'' ) )
                throw InputError( source + ":" + std::to_string( line ) +
                                  ": TOML syntax error: a table header must start with a key name (letters, digits, "
                                  "'_', '-' or a quoted name) after '[' or '[['" );
            i = k - 1;
            line_start = false;
            last = '[';
            continue;
        }
        if ( ch == '=' )
            key_pos = false;
        else if ( ch == '{' || ( ch == ',' && !open.empty() && open.back() == '{' ) )
            key_pos = true;
        if ( ch == '[' || ch == '{' )
            open.push_back( ch );
        else if ( ( ch == ']' || ch == '}' ) && !open.empty() )
        {
            // A closer of the other kind: toml++ 3.3 parses a value at a '}' inside an array and
            // breaks parse_value's precondition ("a = [}", "a = [1,\n}").
            if ( ( ch == ']' ) != ( open.back() == '[' ) )
                throw InputError(
                    source + ":" + std::to_string( line ) + ": TOML syntax error: '" + std::string( 1, ch ) +
                    "' closes " +
                    ( open.back() == '[' ? "an array (opened with '[')" : "an inline table (opened with '{')" ) );
            open.pop_back();
        }
        if ( ch != ' ' && ch != '\t' && ch != '\r' )
        {
            line_start = false;
            last = ch;
        }
    }
}
} // namespace rubble

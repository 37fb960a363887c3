#pragma once
// A scan of TOML text before toml++ parses it, refusing the inputs on which toml++ 3.3 breaks its
// own preconditions (an assertion in a debug build, undefined behaviour in a release build), each
// found by tests/fuzz/fuzz_config.cpp and each invalid TOML anyway, with the file and line:
//  - control characters other than tab, LF, CR anywhere, comments included (a NUL in nested
//    arrays broke parse_value's precondition);
//  - a table header that does not start with a key ("[&", "[[[1]]]", "[[="; upstream issues
//    marzer/tomlplusplus#294 and #301): toml++ enters its key parser and breaks its precondition;
//  - a non-ASCII character outside strings and comments (is_non_ascii_horizontal_whitespace
//    reaches its "unreachable" for U+00A1..U+0499; TOML allows them only in strings and comments);
//  - a quote after a value character ("=2\"x…\"": toml++ reads the string into the number);
//  - a closer of the other kind ("a = [}", "a = [1,\n}"): toml++ parses a value at a terminator.
#include <string>

namespace rubble
{
// Throws InputError "source:line: TOML syntax error: ..." for the first such trap.
void refuseTomlParserTraps( const std::string& text, const std::string& source );
} // namespace rubble

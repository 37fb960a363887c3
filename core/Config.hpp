#pragma once
// Run configuration: a TOML file checked against a schema in which every key is documented with
// its unit, default and accepted range (declared by each floor beside its reader, e.g.
// core/app/run/SpinKeys.cpp; composed by installRubbleConfigSchema). Unknown keys, wrong types and
// out-of-range values raise InputError naming the file, line, key, value and what is accepted.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace rubble
{
enum class ConfigType
{
    Float,
    Integer,
    Boolean,
    String,
    FloatRows // an array of rows, each an array of `row_width` numbers: [[a, b, c], [d, e, f]]
};

using FloatRows = std::vector<std::vector<double>>;
using ConfigValue = std::variant<double, std::int64_t, bool, std::string, FloatRows>;

struct ConfigKey
{
    std::string name; // dotted: "section.key"
    ConfigType type = ConfigType::Float;
    ConfigValue default_value;
    std::string unit; // "s", "m", "kg m^-3", "" for dimensionless
    std::string doc;
    double min = -1e308, max = 1e308; // numeric range (inclusive)
    bool min_exclusive = false;
    std::vector<std::string> choices; // for strings: allowed values (empty = any)
    std::size_t row_width = 0;        // for FloatRows: numbers per row (each within min..max)

    std::string acceptedText() const;
};

// All keys rubble knows, in documentation order: the schema the application installed
// (installRubbleConfigSchema, core/app/pile; a logic_error before that). setConfigSchema refuses a
// key declared twice.
const std::vector<ConfigKey>& configSchema();
void setConfigSchema( std::vector<ConfigKey> keys );

class Config
{
  public:
    // Defaults only.
    Config();
    // Parses and validates. source_name is used in messages (the file name).
    static Config fromString( const std::string& toml_text, const std::string& source_name );
    static Config fromFile( const std::string& path );

    double getFloat( const std::string& key ) const;
    std::int64_t getInt( const std::string& key ) const;
    bool getBool( const std::string& key ) const;
    const std::string& getString( const std::string& key ) const;
    const FloatRows& getFloatRows( const std::string& key ) const;
    const ConfigValue& value( const std::string& key ) const; // any type (formatConfigValue prints it)
    bool isSet( const std::string& key ) const;               // given in the file (not defaulted)

    // Overrides one key from a "section.key=value" string (command line), validated as in a file.
    void set( const std::string& assignment );

    // The full resolved configuration as TOML (every key, defaults included): written into every
    // output file, and readable back by fromString.
    std::string resolvedToml() const;
    const std::string& sourceName() const { return _source; }

    // Documentation of every key: as commented TOML (defaults) or as a Markdown table.
    static std::string defaultsToml();
    static std::string markdownReference();

  private:
    const ConfigValue& lookup( const std::string& key, ConfigType expected ) const;
    std::map<std::string, ConfigValue> _values;
    std::map<std::string, bool> _given;
    std::string _source = "<defaults>";
};

// (core/ConfigText.cpp) Closest known key to a misspelt one (edit distance), or empty when nothing
// is close; a value as TOML text; "a number", "an integer", ... for messages; Levenshtein distance.
std::string nearestConfigKey( const std::string& key );
std::string formatConfigValue( const ConfigValue& v );
const char* configTypeName( ConfigType t );
std::size_t editDistance( const std::string& a, const std::string& b );
} // namespace rubble

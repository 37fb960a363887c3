#pragma once
// rubble's configuration schema: every floor's sections, composed in the order of docs/config.md,
// installed into Config (setConfigSchema). Called once at start by the command line, the tests'
// main and the configuration fuzzer, before any Config is made.
namespace rubble
{
void installRubbleConfigSchema();
} // namespace rubble

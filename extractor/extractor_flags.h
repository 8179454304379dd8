// vpr-extractor's command line: every flag bound to an ExtractorOptions field (defaults in one
// place, shown by --help), the DDS flags through dds::AddDdsFlags, the encoder flags through
// AddEncoderFlags. The inputs keep their order, on the command line and in a config file alike:
// each --images / --video / --camera-device / --dds-camera / --dds-topic starts an input, and
// --source / --role / --transport / --max-rate apply to the input just before them (docs/dds.md,
// "Inputs"). Once parsed, the input folders and files must exist and ExtractorOptions::Check must
// pass: a usage error otherwise.
#pragma once

#include <CLI/CLI.hpp>

#include "extractor/extractor_options.h"

namespace vpr::extractor {

void AddExtractorFlags(CLI::App& app, ExtractorOptions* options);

}  // namespace vpr::extractor

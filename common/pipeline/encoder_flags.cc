#include "pipeline/encoder_flags.h"

#include <cstdint>
#include <limits>

#include "util/command_line.h"
#include "util/flag_checks.h"

namespace vpr {

void AddEncoderFlags(CLI::App& app, const EncoderFlags& f, bool vocab_required) {
  if (f.vocab) {
    app.add_option("--vocab", *f.vocab, "vocabulary file (it records the model, blob, N and q it was learned for)")
        ->type_name("FILE")
        ->check(InputFile())
        ->required(vocab_required)
        ->group("Encoding");
  }
  if (f.model) {
    app.add_option("--model", *f.model, "model spec name or .model file; default: the vocabulary's model")
        ->type_name("NAME|PATH")
        ->group("Encoding");
  }
  if (f.vlad) {
    VladOptions* vlad = f.vlad;
    app.add_option_function<std::string>(
           "--norm", [vlad](const std::string& name) { vlad->normalization = ParseNormalization(name); },
           "VLAD normalisation: global or intra")
        ->type_name("global|intra")
        ->check(OneOf({ToString(VladNormalization::kGlobal), ToString(VladNormalization::kIntra)}))
        ->default_str(ToString(f.vlad->normalization))
        ->group("Encoding");
    app.add_option("--power", f.vlad->power, "signed power normalisation exponent (1 = none)")
        ->type_name("G")
        ->group("Encoding");
  }
  if (f.workers) {
    app.add_option("--workers", *f.workers, "encoding workers, each with its own copy of the network; 0 = one per core")
        ->type_name("N")
        ->check(InRange(0, 1024))
        ->group("Encoding");
    Deprecate(app.add_option("--threads", *f.workers)->check(InRange(0, 1024))->excludes("--workers"), "--workers");
  }
  if (f.max_pixels) {
    app.add_option("--max-pixels", *f.max_pixels,
                   "an image whose header says more than N pixels (width x height) is refused before decoding")
        ->type_name("N")
        ->check(InRange(1, std::numeric_limits<int64_t>::max()))
        ->group("Encoding");
  }
}

}  // namespace vpr

// Model spec text (common/cnn/model_spec.h, ParseModelSpec): refused naming file and line, or a spec
// with every required key.
#include "cnn/model_spec.h"
#include "fuzz_support.h"

VPR_FUZZ_TARGET {
  vpr::fuzz::Refusable([&] {
    const vpr::ModelSpec spec = vpr::ParseModelSpec(std::string(reinterpret_cast<const char*>(data), size), "fuzz.model");
    if (spec.name.empty() || spec.weights.empty() || spec.default_blob.empty() || spec.blobs.empty()) __builtin_trap();
  });
  return 0;
}

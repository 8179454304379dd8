// The answers CSV of vpr-extractor --answers-csv (common/io/answers_csv.h, ParseAnswersCsv).
#include "fuzz_support.h"
#include "io/answers_csv.h"

VPR_FUZZ_TARGET {
  vpr::fuzz::Refusable([&] { vpr::ParseAnswersCsv(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv"); });
  return 0;
}

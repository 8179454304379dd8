#include "db/file_vocabulary.h"

#include "util/check.h"

namespace vpr {

void CheckFileVocabulary(const std::string& what, const std::string& file_id, int file_V, int file_K,
                         const std::string& vocabulary_id, int V, int K) {
  const char* advice = "; start with the vocabulary it was made with, or move the file away";
  if (file_V != V || file_K != K) {
    Fail(what, ": holds descriptors of V=", file_V, " K=", file_K, " (vocabulary '", file_id,
         "'), but the vocabulary in use has V=", V, " K=", K, " (vocabulary '", vocabulary_id, "'): ",
         file_K != K ? "K differs, so its features come from another network layer or model"
                     : "V differs, so it was made with a vocabulary of another size",
         advice);
  }
  VPR_CHECK(file_id == vocabulary_id, what, ": made with vocabulary '", file_id, "', but the vocabulary in use is '",
            vocabulary_id, "' (same shape V=", V, " K=", K, ", other words)", advice);
}

}  // namespace vpr

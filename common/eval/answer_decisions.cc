#include "eval/answer_decisions.h"

#include <algorithm>

#include "util/check.h"

namespace vpr {

std::vector<DecisionSamples> AnswerDecisionSamples(const std::vector<AnswerRecord>& answers, const std::string& path) {
  DecisionSamples cosine{"cosine", {}, {}}, reranked{"reranked", {}, {}}, margin{"margin", {}, {}};
  DecisionSamples sequence{"sequence", {}, {}}, sequence_margin{"sequence-margin", {}, {}};
  bool any_reranked = false, any_sequence = false;
  for (const AnswerRecord& r : answers) {
    any_reranked |= r.reranked;
    any_sequence |= r.sequence_valid;
  }
  for (const AnswerRecord& r : answers) {
    VPR_CHECK(!r.matches.empty(), "answers file '", path, "': query frame ", r.frame, " has no match");
    std::vector<const AnswerMatchRecord*> by_cosine;
    for (const AnswerMatchRecord& m : r.matches) by_cosine.push_back(&m);
    std::stable_sort(by_cosine.begin(), by_cosine.end(), [](const AnswerMatchRecord* a, const AnswerMatchRecord* b) {
      return a->cosine != b->cosine ? a->cosine > b->cosine : a->frame < b->frame;
    });
    std::vector<int> cosine_ranking, final_ranking;
    for (const AnswerMatchRecord* m : by_cosine) cosine_ranking.push_back(static_cast<int>(m->frame));
    for (const AnswerMatchRecord& m : r.matches) final_ranking.push_back(static_cast<int>(m.frame));
    cosine.rankings.push_back(std::move(cosine_ranking));
    cosine.values.push_back(by_cosine.front()->cosine);
    reranked.rankings.push_back(final_ranking);
    reranked.values.push_back(r.matches.front().score);
    margin.rankings.push_back(std::move(final_ranking));
    margin.values.push_back(r.margin);
    if (any_sequence) {
      VPR_CHECK(r.sequence_valid, "answers file '", path, "': query frame ", r.frame,
                " has no sequence result while others have (was the matcher restarted, or were frames sent out of "
                "order?)");
      sequence.rankings.push_back({static_cast<int>(r.sequence_reference_frame)});
      sequence.values.push_back(r.sequence_score);
      sequence_margin.rankings.push_back({static_cast<int>(r.sequence_reference_frame)});
      sequence_margin.values.push_back(r.sequence_margin);
    }
  }
  std::vector<DecisionSamples> out;
  out.push_back(std::move(cosine));
  if (any_reranked) out.push_back(std::move(reranked));
  out.push_back(std::move(margin));
  if (any_sequence) {
    out.push_back(std::move(sequence));
    out.push_back(std::move(sequence_margin));
  }
  return out;
}

}  // namespace vpr

#include "decision/decision_variable.h"

#include "util/check.h"

namespace vpr {

namespace {
constexpr DecisionVariable kAll[] = {DecisionVariable::kCosine, DecisionVariable::kReranked, DecisionVariable::kMargin,
                                     DecisionVariable::kSequence, DecisionVariable::kSequenceMargin};
}  // namespace

const char* ToString(DecisionVariable variable) {
  switch (variable) {
    case DecisionVariable::kCosine: return "cosine";
    case DecisionVariable::kReranked: return "reranked";
    case DecisionVariable::kMargin: return "margin";
    case DecisionVariable::kSequence: return "sequence";
    case DecisionVariable::kSequenceMargin: return "sequence-margin";
  }
  return "?";
}

DecisionVariable ParseDecisionVariable(const std::string& text) {
  for (DecisionVariable v : kAll)
    if (text == ToString(v)) return v;
  Fail("unknown decision variable '", text, "' (known: cosine, reranked, margin, sequence, sequence-margin)");
}

bool IsSequenceVariable(DecisionVariable variable) {
  return variable == DecisionVariable::kSequence || variable == DecisionVariable::kSequenceMargin;
}

}  // namespace vpr

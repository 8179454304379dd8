// Decision variable names (common/decision/decision_variable.h): the names `vpr eval` reports and
// `--decide-on` takes, both ways.
#include "decision/decision_variable.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr {
namespace {

TEST(DecisionVariable, NamesBothWays) {
  const std::vector<std::pair<DecisionVariable, std::string>> all = {{DecisionVariable::kCosine, "cosine"},
                                                                     {DecisionVariable::kReranked, "reranked"},
                                                                     {DecisionVariable::kMargin, "margin"},
                                                                     {DecisionVariable::kSequence, "sequence"},
                                                                     {DecisionVariable::kSequenceMargin, "sequence-margin"}};
  for (const auto& [v, name] : all) {
    EXPECT_EQ(ToString(v), name);
    EXPECT_EQ(ParseDecisionVariable(name), v);
    EXPECT_EQ(IsSequenceVariable(v), name.rfind("sequence", 0) == 0) << name;
    EXPECT_LE(name.size(), 16u);  // fits the wire's string<16> decided_on
  }
  EXPECT_VPR_ERROR(ParseDecisionVariable("Margin"), "'Margin'", "cosine, reranked, margin, sequence, sequence-margin");
  EXPECT_VPR_ERROR(ParseDecisionVariable(""), "''");
}

}  // namespace
}  // namespace vpr

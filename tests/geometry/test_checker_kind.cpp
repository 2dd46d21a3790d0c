// The checker-kind table (ezlift/geometry/checker_kind.h): names, parsing and the texts built
// from it, which the command line and the bindings show.
#include <string>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/checker_kind.h"
#include "ezlift/io/input_error.h"

using namespace ezlift::geometry;

TEST(CheckerKind, EveryRowParsesBackToItsKind) {
  ASSERT_EQ(checkerKinds().size(), 2u);
  for (const auto& row : checkerKinds()) {
    EXPECT_EQ(parseCheckerKind(row.name), row.kind);
    EXPECT_EQ(checkerKindName(row.kind), row.name);
    EXPECT_EQ(findCheckerKind(row.name), &row);
  }
  EXPECT_EQ(findCheckerKind("Mesh"), nullptr);
  EXPECT_EQ(checkerKindName(kDefaultCheckerKind), "analytic");
  EXPECT_EQ(AnalyticChecker({}, Domain{}).name(), "analytic");
}

TEST(CheckerKind, MessagesAndHelpAreTheDocumentedOnes) {
  try {
    (void)parseCheckerKind("fcl", "<argument>", "--checker");
    ADD_FAILURE() << "parsed an unknown checker";
  } catch (const ezlift::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "<argument>: --checker: must be 'analytic' or 'mesh', got 'fcl'");
  }
  EXPECT_EQ(checkerHelp(), "analytic (default) or mesh");
  EXPECT_EQ(checkerNameList(", ", ", "), "analytic, mesh");
  EXPECT_EQ(checkerNameList(", ", " nor ", "\""), "\"analytic\" nor \"mesh\"");
}

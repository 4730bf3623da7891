// The one result contract (lvstab/core/status.h): every solver result has outcome(),
// briefReport() and fullReport(), and its module status maps to what a user needs.
#include <gtest/gtest.h>

#include "lvstab/core/status.h"
#include "lvstab/fit/order_selection.h"
#include "lvstab/fit/vector_fit.h"
#include "lvstab/flight/loop_analysis.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/structure/modal_analysis.h"
#include "test_support.h"

namespace lvstab {
namespace {

static_assert(SolverResult<fit::VectorFitResult>);
static_assert(SolverResult<fit::VectorFitSummary>);
static_assert(SolverResult<fit::OrderSelectionResult>);
static_assert(SolverResult<structure::ModalResult>);
static_assert(SolverResult<pogo::DirectResult>);
static_assert(SolverResult<pogo::FastResult>);
static_assert(SolverResult<pogo::ExactResult>);
static_assert(SolverResult<pogo::PogoResult>);
static_assert(SolverResult<flight::LoopAnalysis>);

TEST(Status, UsableCodes) {
  EXPECT_TRUE(Status().ok());
  EXPECT_TRUE(Status().isUsable());
  EXPECT_TRUE(Status(StatusCode::kWarning, "w").isUsable());
  EXPECT_TRUE(Status(StatusCode::kTargetNotMet, "t").isUsable());
  EXPECT_FALSE(Status(StatusCode::kIncomplete, "i").isUsable());
  EXPECT_FALSE(Status(StatusCode::kNotConverged, "n").isUsable());
  EXPECT_FALSE(Status(StatusCode::kFailed, "f").isUsable());
}

TEST(Status, WorseKeepsTheMoreSevere) {
  const Status warning(StatusCode::kWarning, "a", "first");
  const Status incomplete(StatusCode::kIncomplete, "b", "second");
  EXPECT_EQ(warning.worse(incomplete).code(), StatusCode::kIncomplete);
  EXPECT_EQ(incomplete.worse(warning).message(), "second");
  EXPECT_EQ(warning.worse(Status()).message(), "first");
}

TEST(Status, BriefReportNamesCodeDetailAndMessage) {
  const Status s(StatusCode::kIncomplete, "count mismatch", "7 counted, 6 found");
  EXPECT_EQ(s.briefReport(), "incomplete (count mismatch): 7 counted, 6 found");
}

TEST(ResultContract, ExactCountMismatchIsNotUsable) {
  pogo::ExactResult r;
  r.completeness.status = pogo::CompletenessStatus::kComplete;
  EXPECT_TRUE(r.outcome().ok());
  r.not_converged = 1;
  EXPECT_EQ(r.outcome().code(), StatusCode::kNotConverged);
  r.not_converged = 0;
  r.completeness.status = pogo::CompletenessStatus::kMismatch;
  r.completeness.count = 7;
  r.completeness.found = 6;
  EXPECT_EQ(r.outcome().code(), StatusCode::kIncomplete);
  EXPECT_FALSE(r.outcome().isUsable());
  EXPECT_NE(r.briefReport().find("incomplete"), std::string::npos);
}

TEST(ResultContract, DirectMethodCannotProveCompleteness) {
  pogo::DirectResult r;
  r.starts = 10;
  r.converged_starts = 3;
  EXPECT_EQ(r.outcome().code(), StatusCode::kWarning);
  EXPECT_TRUE(r.outcome().isUsable());
  r.converged_starts = 0;
  EXPECT_FALSE(r.outcome().isUsable());
}

TEST(ResultContract, FitToleranceNotReachedIsUsableButNotOk) {
  fit::VectorFitSummary s;
  s.status = fit::VectorFitStatus::kToleranceNotReached;
  EXPECT_EQ(s.outcome().code(), StatusCode::kTargetNotMet);
  EXPECT_TRUE(s.outcome().isUsable());
  s.status = fit::VectorFitStatus::kIllConditioned;
  EXPECT_FALSE(s.outcome().isUsable());
  s.status = fit::VectorFitStatus::kConverged;
  EXPECT_TRUE(s.outcome().ok());
}

TEST(ResultContract, FlightNyquistDisagreementIsIncomplete) {
  flight::LoopAnalysis r;
  EXPECT_TRUE(r.outcome().ok());
  r.status = flight::AnalysisStatus::kStabilityDisagreement;
  EXPECT_EQ(r.outcome().code(), StatusCode::kIncomplete);
  r.status = flight::AnalysisStatus::kNyquistIterationLimit;
  EXPECT_EQ(r.outcome().code(), StatusCode::kNotConverged);
}

TEST(ResultContract, ModalStatuses) {
  structure::ModalResult r;
  r.status = structure::ModalStatus::kConverged;
  EXPECT_TRUE(r.outcome().ok());
  r.status = structure::ModalStatus::kInaccurate;
  EXPECT_FALSE(r.outcome().isUsable());
}

// The default example, exact and direct: the exact analysis ends ok; the direct one is
// incomplete (no count); every part's report is non-empty.
TEST(ResultContract, DefaultExampleEveryMethod) {
  const model::Vehicle v = model::loadVehicle(testing::sourcePath("examples/stage1_60s.yaml"));
  for (const pogo::Method m : {pogo::Method::kExact, pogo::Method::kDirect}) {
    pogo::Overrides o;
    o.method = m;
    const pogo::PogoResult r = pogo::analyze(v, o).result;
    if (m == pogo::Method::kDirect) {
      ASSERT_TRUE(r.direct);
      // The direct result itself is usable with a warning; the analysis built on it alone
      // cannot prove completeness, so the POGO verdict is incomplete (exit 3).
      EXPECT_EQ(r.direct->outcome().code(), StatusCode::kWarning);
      EXPECT_EQ(r.outcome().code(), StatusCode::kIncomplete) << r.outcome().briefReport();
      EXPECT_FALSE(r.direct->fullReport().empty());
    } else {
      ASSERT_TRUE(r.exact && r.fast);
      EXPECT_TRUE(r.outcome().ok()) << r.outcome().briefReport();
      EXPECT_TRUE(r.exact->outcome().ok());
      EXPECT_TRUE(r.fast->outcome().ok());
      EXPECT_NE(r.exact->fullReport().find("counting region"), std::string::npos);
      EXPECT_NE(r.fast->fullReport().find("fit:"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace lvstab

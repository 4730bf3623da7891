// Limits on model files (lvstab/io/limits.h), the problem cap, and the range tables
// (lvstab/io/ranges.h) as applied by NodeView.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "io/ranges_internal.h"
#include "lvstab/io/document.h"
#include "lvstab/io/limits.h"
#include "lvstab/io/ranges.h"
#include "test_support.h"

namespace lvstab::io {
namespace {

std::string problemsOf(const Document& doc) {
  try {
    doc.throwIfProblems();
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "";
}

std::string parseError(const std::string& text) {
  try {
    (void)Document::fromString(text, "m.yaml");
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "";
}

std::string flowList(std::size_t items) {
  std::string text = "structure:\n  nodes: [";
  for (std::size_t i = 0; i < items; ++i) text += i ? ", 1" : "1";
  return text + "]\n";
}

TEST(Limits, AtMostOneHundredProblemsArePrintedAndTheRestCounted) {
  const std::size_t items = 250;
  const Document doc = Document::fromString(flowList(items), "m.yaml");
  for (const NodeView& n : doc.root().child("structure").child("nodes").elements()) {
    (void)n.requiredString("id");  // each item is a number, not a map: one problem each
  }
  const std::string text = problemsOf(doc);
  EXPECT_NE(text.find("250 problems in the model"), std::string::npos) << text.substr(0, 200);
  EXPECT_NE(text.find("... and 150 more"), std::string::npos);
  const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  EXPECT_EQ(lines, kMaxReportedProblems + 1);  // header + 100 problems, then the "more" line
  EXPECT_EQ(doc.diagnostics().count(), items);
}

TEST(Limits, NestingDeeperThanTheLimitIsAClearError) {
  const std::size_t depth = kMaxNestingDepth + 5;
  const std::string text = "structure: " + std::string(depth, '[') + "1" + std::string(depth, ']');
  const std::string e = parseError(text);
  EXPECT_NE(e.find("nesting deeper than 64 levels"), std::string::npos) << e;
  // yaml-cpp's own guard (far deeper) gives the same message, not "bad file".
  const std::string deep(100000, '[');
  const std::string e2 = parseError("structure: " + deep);
  EXPECT_NE(e2.find("nesting deeper than"), std::string::npos) << e2.substr(0, 200);
}

TEST(Limits, ListLongerThanTheLimitIsRefusedWithItsSize) {
  const std::string e = parseError(flowList(kMaxCollectionSize + 1));
  EXPECT_NE(e.find("a list of 100001 items (at most 100000"), std::string::npos) << e;
}

TEST(Limits, FileLargerThanTheLimitIsRefusedBeforeParsing) {
  const std::string e = parseError("# " + std::string(kMaxFileBytes, 'x') + "\nname: a\n");
  EXPECT_NE(e.find("above the 4 MiB a model file may have"), std::string::npos) << e;
}

TEST(Limits, AliasBombIsRefused) {
  std::string text = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int level = 1; level <= 8; ++level) {
    text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *a" : "*a") + std::to_string(level - 1);
    text += "]\n";
  }
  const std::string e = parseError(text);
  EXPECT_NE(e.find("more than 5000000 values"), std::string::npos) << e;
}

TEST(Limits, ControlBytesAreRefusedWithTheirPlace) {
  constexpr char kText[] = "structure:\n  nodes: [a\0b]\n";
  const std::string e = parseError(std::string(kText, sizeof(kText) - 1));
  EXPECT_NE(e.find("m.yaml:2:12: control byte 0x00"), std::string::npos) << e;
}

TEST(Limits, MissingFileIsAModelFileError) {
  try {
    (void)Document::loadFile("/nonexistent/model.yaml");
    FAIL() << "no exception";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------- ranges

std::string readStructureMass(const std::string& value, bool allow_implausible = false) {
  const std::string text = std::string(allow_implausible ? "allow_implausible: true\n" : "") +
                           "structure:\n  nodes: [{id: a, mass: " + value + "}]\n";
  const Document doc = Document::fromString(text, "m.yaml");
  for (const NodeView& n : doc.root().child("structure").child("nodes").elements()) {
    (void)n.requiredNumber("mass", Check::kPositive);
  }
  return problemsOf(doc);
}

TEST(Ranges, ValidRangeIsEnforced) {
  EXPECT_EQ(readStructureMass("1500.0"), "");
  const std::string e = readStructureMass("1e300");
  EXPECT_NE(e.find("structure.nodes[0].mass: expected lumped mass of a node in (0, 1e+12] kg, "
                   "found '1e300'"),
            std::string::npos)
      << e;
  // allow_implausible does not widen the valid range.
  EXPECT_NE(readStructureMass("1e300", true).find("expected lumped mass"), std::string::npos);
}

TEST(Ranges, PlausibleRangeIsEnforcedUnlessAllowed) {
  const std::string e = readStructureMass("1e9");
  EXPECT_NE(e.find("'1e9' is outside the plausible range [0.001, 1e+07] kg"), std::string::npos)
      << e;
  EXPECT_NE(e.find("allow_implausible: true"), std::string::npos) << e;
  EXPECT_EQ(readStructureMass("1e9", true), "");
}

TEST(Ranges, SubnormalAndQuotedNumbersAreErrors) {
  EXPECT_NE(readStructureMass("1e-320").find("subnormal"), std::string::npos);
  EXPECT_NE(readStructureMass("4.9e-324").find("subnormal"), std::string::npos);
  EXPECT_NE(readStructureMass("'12'").find("quoted string '12'"), std::string::npos);
  EXPECT_NE(readStructureMass("\"12\"").find("quoted string '12'"), std::string::npos);
}

TEST(Ranges, PathsAreNormalizedForListsPlanesAndTables) {
  EXPECT_EQ(rangePath("structure.springs[12].stiffness"), "structure.springs[].stiffness");
  EXPECT_EQ(rangePath("flight.pitch.aero.velocity"), "flight.aero.velocity");
  EXPECT_EQ(rangePath("flight.aero.velocity.value[3]"), "flight.aero.velocity");
  EXPECT_EQ(rangePath("flight.yaw.aero.velocity.time[3]"), "flight.time[]");
  ASSERT_NE(findRange("flight.bending[0].at.gimbal.phi"), nullptr);
  EXPECT_EQ(findRange("flight.bending[0].at.gimbal.phi")->path, "flight.bending[].at.*.phi");
  EXPECT_EQ(findRange("structure.nosuchfield"), nullptr);
}

TEST(Ranges, EveryEntryIsConsistent) {
  for (const SectionRanges& section : allRanges()) {
    for (const FieldRange& f : section.fields) {
      SCOPED_TRACE(std::string(f.path));
      EXPECT_TRUE(f.path.starts_with(section.section));
      EXPECT_LT(f.valid_min, f.valid_max);
      EXPECT_LE(f.plausible_min, f.plausible_max);
      EXPECT_GE(f.plausible_min, f.valid_min);
      EXPECT_LE(f.plausible_max, f.valid_max);
      EXPECT_FALSE(f.unit.empty());
      EXPECT_FALSE(f.description.empty());
    }
  }
}

/// docs/<module>.md holds the table of its section exactly as io::rangesMarkdown prints it.
TEST(Ranges, DocsShowEverySectionTable) {
  for (const auto& [section, doc] :
       {std::pair{"structure", "docs/structure.md"}, std::pair{"propulsion", "docs/propulsion.md"},
        std::pair{"pogo", "docs/pogo.md"}, std::pair{"flight", "docs/flight.md"}}) {
    std::ifstream in(testing::sourcePath(doc));
    std::stringstream text;
    text << in.rdbuf();
    const std::string table = rangesMarkdown(section);
    EXPECT_NE(text.str().find(table), std::string::npos)
        << doc << " lacks (or has an outdated copy of) the range table:\n"
        << table;
  }
}

}  // namespace
}  // namespace lvstab::io

#include "lvstab/io/document.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lvstab/io/atomic_file.h"
#include "lvstab/io/csv.h"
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

TEST(Document, ReadsValuesWithPaths) {
  const Document doc = Document::fromString(
      "structure:\n  nodes:\n    - {id: a, mass: 3.0}\n    - {id: b, mass: 4.5}\n", "m.yaml");
  const NodeView nodes = doc.root().child("structure").child("nodes");
  const std::vector<NodeView> list = nodes.elements();
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1].path(), "structure.nodes[1]");
  EXPECT_EQ(list[1].requiredString("id"), "b");
  EXPECT_DOUBLE_EQ(list[1].requiredNumber("mass", Check::kPositive), 4.5);
  EXPECT_EQ(list[1].location().line, 4);
  EXPECT_EQ(problemsOf(doc), "");
}

TEST(Document, ReportsEveryProblemWithFileLineAndPath) {
  const Document doc = Document::fromString(
      "structure:\n  nodes:\n    - {id: a, mass: -3.0}\n    - {id: b, mas: 4.5}\n", "m.yaml");
  for (const NodeView& n : doc.root().child("structure").child("nodes").elements()) {
    n.allowOnlyKeys({"id", "mass"});
    (void)n.requiredNumber("mass", Check::kPositive);
  }
  const std::string text = problemsOf(doc);
  EXPECT_NE(text.find("m.yaml:3:"), std::string::npos) << text;
  EXPECT_NE(text.find("structure.nodes[0].mass: expected a positive number, found '-3.0'"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("structure.nodes[1].mas: unknown key 'mas'"), std::string::npos) << text;
  EXPECT_NE(text.find("structure.nodes[1].mass: missing required field 'mass'"), std::string::npos)
      << text;
  EXPECT_EQ(doc.diagnostics().count(), 3u);
}

TEST(Document, RejectsNonNumbersNanAndInfinity) {
  const Document doc = Document::fromString("a: abc\nb: .nan\nc: .inf\nd: [1, 2]\n", "x.yaml");
  EXPECT_TRUE(std::isnan(doc.root().requiredNumber("a")));
  EXPECT_TRUE(std::isnan(doc.root().requiredNumber("b")));
  EXPECT_TRUE(std::isnan(doc.root().requiredNumber("c")));
  EXPECT_TRUE(std::isnan(doc.root().requiredNumber("d")));
  EXPECT_EQ(doc.diagnostics().count(), 4u);
}

TEST(Document, DuplicateKeysAreErrors) {
  const Document doc = Document::fromString("a: 1\na: 2\n", "x.yaml");
  EXPECT_FALSE(doc.root().allowOnlyKeys({"a"}));
  EXPECT_NE(problemsOf(doc).find("duplicate key 'a'"), std::string::npos);
}

TEST(Document, MalformedYamlThrowsWithLine) {
  try {
    (void)Document::fromString("a: [1, 2\nb: 3\n", "bad.yaml");
    FAIL() << "expected ModelFileError";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not well-formed"), std::string::npos) << e.what();
  }
}

TEST(Document, JsonIsAccepted) {
  const Document doc = Document::fromString(
      "{\"structure\": {\"nodes\": [{\"id\": \"a\", \"mass\": 2}]}}", "m.json");
  const std::vector<NodeView> nodes = doc.root().child("structure").child("nodes").elements();
  ASSERT_EQ(nodes.size(), 1u);
  EXPECT_DOUBLE_EQ(nodes[0].requiredNumber("mass"), 2.0);
  EXPECT_EQ(problemsOf(doc), "");
}

TEST(Document, IntegersAndChoices) {
  const Document doc = Document::fromString("n: 4\nm: 4.5\nk: fast\n", "x.yaml");
  EXPECT_EQ(doc.root().requiredInteger("n", 1, 10), 4);
  (void)doc.root().requiredInteger("m", 1, 10);
  EXPECT_EQ(doc.root().requiredChoice("k", {"fast", "direct"}), "fast");
  (void)doc.root().requiredChoice("n", {"fast", "direct"});
  EXPECT_EQ(doc.diagnostics().count(), 2u);
}

TEST(Document, MissingFileIsAnInputError) {
  EXPECT_THROW((void)Document::loadFile("/nonexistent/vehicle.yaml"), ModelFileError);
}

TEST(AtomicFile, WritesWholeFileAndRejectsMissingDirectory) {
  const auto dir = testing::makeTempDir("atomic");
  writeFileAtomically(dir / "out.json", "{\"a\": 1}\n");
  const auto csv = testing::writeTextFile(dir / "t.csv", "");
  EXPECT_TRUE(std::filesystem::exists(dir / "out.json"));
  EXPECT_EQ(std::filesystem::file_size(dir / "out.json"), 9u);
  EXPECT_THROW(writeFileAtomically(dir / "missing" / "out.json", "x"), InputError);
  // No temporary file left behind.
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++count;
  }
  EXPECT_EQ(count, 2);
  std::filesystem::remove_all(dir);
}

TEST(Csv, ReadsAndValidates) {
  const auto dir = testing::makeTempDir("csv");
  const auto good = testing::writeTextFile(dir / "good.csv", "# comment\nf, a\n1, 2\n3, 4.5e1\n");
  const CsvTable table = readCsv(good);
  ASSERT_EQ(table.values.rows(), 2);
  EXPECT_DOUBLE_EQ(table.values(1, 1), 45.0);
  EXPECT_EQ(table.columnIndex("a"), 1);
  const auto ragged = testing::writeTextFile(dir / "ragged.csv", "f,a\n1,2\n3\n");
  try {
    (void)readCsv(ragged);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ragged.csv:3: expected 2 values"), std::string::npos)
        << e.what();
  }
  const auto nan = testing::writeTextFile(dir / "nan.csv", "f,a\n1,nan\n");
  EXPECT_THROW((void)readCsv(nan), InputError);
  const auto text = testing::writeTextFile(dir / "text.csv", "f,a\n1,x\n");
  EXPECT_THROW((void)readCsv(text), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lvstab::io

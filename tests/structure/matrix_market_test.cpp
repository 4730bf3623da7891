// Matrix Market reader: formats accepted, and every malformed file named with file:line.
#include "lvstab/structure/matrix_market.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "test_support.h"

namespace lvstab::structure {
namespace {

using ::testing::HasSubstr;

std::string errorOf(const std::string& text) {
  static int counter = 0;
  const std::filesystem::path dir = testing::makeTempDir("mtx");
  const std::filesystem::path path = dir / ("m" + std::to_string(counter++) + ".mtx");
  testing::writeTextFile(path, text);
  try {
    (void)readMatrixMarket(path);
  } catch (const InputError& e) {
    const std::string what = e.what();
    // Every message starts with the file name and a line.
    EXPECT_EQ(what.rfind(path.string() + ":", 0), 0u) << what;
    return what;
  }
  return {};
}

SparseMatrixd readText(const std::string& text) {
  const std::filesystem::path path = testing::makeTempDir("mtx-ok") / "m.mtx";
  testing::writeTextFile(path, text);
  return readMatrixMarket(path);
}

TEST(MatrixMarket, CoordinateGeneralSymmetricAndArray) {
  MatrixXd expected(2, 2);
  expected << 4.0, -1.0, -1.0, 3.0;
  const SparseMatrixd general = readText(
      "%%MatrixMarket matrix coordinate real general\n% comment\n\n2 2 4\n1 1 4\n1 2 -1\n2 1 "
      "-1\n2 2 3\n");
  const SparseMatrixd symmetric =
      readText("%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 4\n2 1 -1\n2 2 3\n");
  const SparseMatrixd array =
      readText("%%MatrixMarket matrix array real general\n2 2\n4\n-1\n-1\n3\n");
  const SparseMatrixd array_sym =
      readText("%%MATRIXMARKET MATRIX ARRAY INTEGER SYMMETRIC\n2 2\n4\n-1\n3\n");
  for (const SparseMatrixd* m : {&general, &symmetric, &array, &array_sym}) {
    EXPECT_TRUE(testing::matricesNear(MatrixXd(*m), expected, 0.0, testing::Tolerance::kAbsolute));
  }
}

TEST(MatrixMarket, RepeatedEntriesAreSummed) {
  const SparseMatrixd m =
      readText("%%MatrixMarket matrix coordinate real general\n1 1 2\n1 1 2.5\n1 1 0.5\n");
  EXPECT_DOUBLE_EQ(m.coeff(0, 0), 3.0);
}

TEST(MatrixMarket, WriteThenReadIsExact) {
  SparseMatrixd m(3, 3);
  m.insert(0, 0) = 1.0 / 3.0;
  m.insert(1, 0) = -2.0e9 / 7.0;
  m.insert(0, 1) = -2.0e9 / 7.0;
  m.insert(2, 2) = 1e-300;
  const std::filesystem::path dir = testing::makeTempDir("mtx-w");
  for (bool symmetric : {true, false}) {
    writeMatrixMarket(dir / "m.mtx", m, symmetric);
    const SparseMatrixd back = readMatrixMarket(dir / "m.mtx");
    EXPECT_TRUE(
        testing::matricesNear(MatrixXd(back), MatrixXd(m), 0.0, testing::Tolerance::kAbsolute));
  }
}

TEST(MatrixMarket, MalformedFiles) {
  EXPECT_THAT(errorOf(""), HasSubstr(":1: empty file"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n"),
              HasSubstr(":1: expected field 'real' (or 'integer'), found 'complex'"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate pattern general\n1 1 1\n1 1\n"),
              HasSubstr(":1: expected field 'real'"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate real hermitian\n1 1 1\n1 1 1\n"),
              HasSubstr(":1: expected symmetry 'general' or 'symmetric', found 'hermitian'"));
  EXPECT_THAT(errorOf("matrix\n"), HasSubstr(":1: expected the header '%%MatrixMarket"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate real general\n% only comments\n"),
              HasSubstr(":2: missing the size line"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate real general\n2 x 1\n"),
              HasSubstr(":2: expected the size line 'rows columns entries'"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate real symmetric\n2 3 1\n1 1 1\n"),
              HasSubstr(":2: a symmetric matrix must be square, found 2 x 3"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1\n3 1 1\n"),
              HasSubstr(":4: entry (3, 1) is outside the 2 x 2 matrix"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1\n2 2 nan\n"),
              HasSubstr(":4: expected an entry 'row column value'"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 1\n2 2 1\n"),
              HasSubstr(":4: expected 3 entries, found 2"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 1\n2 2 1\n"),
              HasSubstr(":4: more entries than the 1 announced"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix coordinate real symmetric\n2 2 1\n1 2 1\n"),
              HasSubstr(":3: entry (1, 2) is above the diagonal"));
  EXPECT_THAT(errorOf("%%MatrixMarket matrix array real general\n2 2\n1\n2\nthree\n4\n"),
              HasSubstr(":5: expected one finite number, found 'three'"));
  EXPECT_THROW((void)readMatrixMarket("/nonexistent/lvstab/M.mtx"), InputError);
}

}  // namespace
}  // namespace lvstab::structure

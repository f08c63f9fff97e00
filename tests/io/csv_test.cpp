#include "gdrag/io/csv.hpp"

#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"

using gdrag::UserError;
using gdrag::io::CsvTable;
using gdrag::io::CsvWriter;
using ::testing::HasSubstr;

TEST(Csv, ReadsHeaderAndNumbers) {
  const CsvTable t = CsvTable::parse("a, b\n1,2.5\n\n3,-4e-3\n", "mem.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.numbers("b"), (std::vector<double>{2.5, -4e-3}));
}

TEST(Csv, MissingColumnNamesFileAndColumns) {
  const CsvTable t = CsvTable::parse("a,b\n1,2\n", "mem.csv");
  try {
    (void)t.numbers("z");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("mem.csv"));
    EXPECT_THAT(e.what(), HasSubstr("'z'"));
    EXPECT_THAT(e.what(), HasSubstr("a,b"));
  }
}

TEST(Csv, TruncatedRowNamesLine) {
  try {
    (void)CsvTable::parse("a,b\n1,2\n3\n", "mem.csv");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("line 3"));
  }
}

TEST(Csv, NonNumbersAndNaNAreErrors) {
  const CsvTable t = CsvTable::parse("a\nfoo\nnan\n", "mem.csv");
  EXPECT_THROW((void)t.number(0, 0), UserError);
  EXPECT_THROW((void)t.number(1, 0), UserError);
}

TEST(Csv, WriterRoundTripsDoublesExactly) {
  std::ostringstream out;
  CsvWriter w(out, {"x", "y"});
  w.row(0.1 + 0.2, 1.0 / 3.0);
  const CsvTable t = CsvTable::parse(out.str(), "mem.csv");
  EXPECT_EQ(t.number(0, 0), 0.1 + 0.2);
  EXPECT_EQ(t.number(0, 1), 1.0 / 3.0);
}

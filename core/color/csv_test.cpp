#include "color/csv.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "base/error.h"
#include "base/limits.h"
#include "color/embedded_data.h"

namespace morpho {
namespace {

// Expects parse_csv to throw InputError whose message starts with "where:" and contains `reason`.
void expect_error(const std::string& text, const std::string& where, const std::string& reason) {
  try {
    parse_csv(text, "spd.csv");
    FAIL() << "no error for:\n" << text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(where, 0), 0u) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
  }
}

TEST(Csv, ParsesCommentsHeaderAndRows) {
  const CsvTable t = parse_csv("# source\n#  more\nwavelength_nm, value\n400,0.5\n410, 1.10E-1\n\n420,+2\n", "x.csv");
  ASSERT_EQ(t.columns.size(), 2u);
  EXPECT_EQ(t.columns[1], "value");
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(t.rows[1][1], 0.11);
  EXPECT_DOUBLE_EQ(t.rows[2][1], 2.0);
  EXPECT_EQ(t.line_numbers[0], 4);
  EXPECT_EQ(t.line_numbers[2], 7);
  EXPECT_EQ(t.column("value")[0], 0.5);
}

TEST(Csv, AcceptsCrlfAndByteOrderMark) {
  const CsvTable t = parse_csv("\xEF\xBB\xBFwavelength_nm,value\r\n400,1\r\n500,2\r\n", "crlf.csv");
  EXPECT_EQ(t.columns[0], "wavelength_nm");
  EXPECT_EQ(t.rows.size(), 2u);
}

TEST(Csv, RejectsEmptyAndHeaderOnlyFiles) {
  expect_error("", "spd.csv:1:", "empty file");
  expect_error("# only a comment\n\n", "spd.csv:", "empty file");
  expect_error("wavelength_nm,value\n", "spd.csv:", "no data rows");
}

TEST(Csv, RejectsMalformedLines) {
  expect_error("wavelength_nm,value\n400,1\n410\n", "spd.csv:3:", "expected 2 fields, got 1");
  expect_error("wavelength_nm,value\n400,1,3\n", "spd.csv:2:", "expected 2 fields, got 3");
  expect_error("wavelength_nm,value\n400,abc\n", "spd.csv:2:", "not a number: 'abc'");
  expect_error("wavelength_nm,value\n400,1.5x\n", "spd.csv:2:", "not a number");
  expect_error("wavelength_nm,value\n400,\n", "spd.csv:2:", "empty field in column 2");
  expect_error("wavelength_nm,value\n400;1\n", "spd.csv:2:", "expected 2 fields, got 1");
  expect_error("wavelength_nm,value\n400 1\n", "spd.csv:2:", "expected 2 fields");
  expect_error("value\n400\n", "spd.csv:1:", "header needs at least 2");
  expect_error("wavelength_nm,\n400,1\n", "spd.csv:1:", "empty column name");
}

TEST(Csv, RejectsNonFiniteNumbers) {
  expect_error("wavelength_nm,value\n400,NaN\n", "spd.csv:2:", "not a finite number");
  expect_error("wavelength_nm,value\n400,nan\n", "spd.csv:2:", "not a finite number");
  expect_error("wavelength_nm,value\n400,inf\n", "spd.csv:2:", "not a finite number");
  expect_error("wavelength_nm,value\n400,-Infinity\n", "spd.csv:2:", "not a finite number");
  expect_error("wavelength_nm,value\n400,1e999\n", "spd.csv:2:", "out of range");
}

TEST(Csv, RejectsUnsortedAndDuplicateWavelengths) {
  expect_error("wavelength_nm,value\n400,1\n390,1\n", "spd.csv:3:", "strictly increasing (390 after 400)");
  expect_error("wavelength_nm,value\n400,1\n400,1\n", "spd.csv:3:", "strictly increasing");
  CsvOptions unsorted;
  unsorted.require_increasing_first_column = false;
  EXPECT_EQ(parse_csv("a,b\n2,1\n1,1\n", "t", unsorted).rows.size(), 2u);
}

TEST(Csv, RejectsBinaryData) {
  const char raw[] = "wavelength_nm,value\n400,1\0\n";
  const std::string text(raw, sizeof(raw) - 1);
  expect_error(text, "spd.csv:1:", "NUL byte");
}

TEST(Csv, UnknownColumnListsColumns) {
  const CsvTable t = parse_csv("wavelength_nm,n,k\n400,1,0\n", "nk.csv");
  try {
    t.column("kappa");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("columns: wavelength_nm, n, k"), std::string::npos) << e.what();
  }
}

TEST(Csv, ReadsFilesAndNamesMissingOnes) {
  const std::string path = ::testing::TempDir() + "morpho_csv_test.csv";
  {
    std::ofstream f(path);
    f << "# test\nwavelength_nm,value\n400,1\n500,x\n";
  }
  try {
    read_csv_file(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":4:", 0), 0u) << e.what();
  }
  std::remove(path.c_str());
  EXPECT_THROW(read_csv_file("/nonexistent/dir/none.csv"), InputError);
}

TEST(Csv, EveryEmbeddedDataFileParses) {
  ASSERT_GE(embedded_data_files().size(), 21u);
  for (const EmbeddedFile& file : embedded_data_files()) {
    const CsvTable t = parse_csv(file.text, file.name);
    EXPECT_EQ(t.columns[0], "wavelength_nm") << file.name;
    EXPECT_GE(t.rows.size(), 29u) << file.name;
  }
  EXPECT_THROW(embedded_data_text("no_such_file.csv"), InputError);
}

// Issue 13: unclear messages ("empty file" for a directory, '' for non-UTF-8) and no size limit.
TEST(Csv, NamesDirectoriesDevicesNulPathsNonUtf8AndOversizedFiles) {
  auto message = [](const std::string& path) {
    try {
      read_csv_file(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(::testing::TempDir()).find("it is a directory"), std::string::npos);
  EXPECT_NE(message("/dev/zero").find("not a regular file"), std::string::npos);
  EXPECT_NE(message(std::string("/tmp/a\0b.csv", 12)).find("NUL character"), std::string::npos);
  const std::string latin1 = ::testing::TempDir() + "morpho_latin1.csv";
  {
    std::ofstream f(latin1, std::ios::binary);
    f << "wavelength_nm,valeur\n400,1\n# \xe9t\xe9\n500,2\n";
  }
  EXPECT_NE(message(latin1).find(":3: not UTF-8 text (byte 0xe9)"), std::string::npos) << message(latin1);
  const std::string huge = ::testing::TempDir() + "morpho_huge.csv";
  {
    std::ofstream f(huge, std::ios::binary);
    f.seekp(limits::kMaxCsvBytes + 1);
    f.put('\n');
  }
  EXPECT_NE(message(huge).find("larger than 64 MiB"), std::string::npos) << message(huge);
  std::remove(latin1.c_str());
  std::remove(huge.c_str());
}

}  // namespace
}  // namespace morpho

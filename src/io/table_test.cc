#include "quadlab/io/table.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "quadlab/core/error.h"

namespace quadlab::io {
namespace {

const std::string kData = std::string(QUADLAB_SOURCE_DIR) + "/tests/data/tables/";

// Message of the InputError thrown by f (fails the test if none is thrown).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

Table parse(const std::string& text, TableReadOptions opt = {}) {
  return parse_table_text(text, "t.csv", opt);
}

TableReadOptions skipping() {
  TableReadOptions o;
  o.skip_bad_lines = true;
  return o;
}

// A file under /tmp removed at the end of the test.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& content, const std::string& name = "t") {
    path = (std::filesystem::temp_directory_path() /
            ("quadlab_table_test_" + std::to_string(::getpid()) + "_" + name))
               .string();
    std::ofstream(path, std::ios::binary) << content;
  }
  ~TempFile() { std::remove(path.c_str()); }
};

// ---- good-but-odd files (tests/data/tables): exact values -------------------------------------
// Every expected value below is the decimal text of the file; from_chars rounds correctly, so the
// comparisons are exact (==) against the same decimal literals.

TEST(ReadTable, FirmwareLogLoadsAsIs) {
  // SPEC.md: time s, r, PWM_4, PWM_2, gyro rate, angle; tab-separated, no header, CRLF.
  const Table t = read_table(kData + "firmware.tsv");
  EXPECT_TRUE(t.names.empty());
  ASSERT_EQ(t.rows(), 6);
  ASSERT_EQ(t.cols(), 6);
  EXPECT_EQ(t.data(0, 0), 0.01);
  EXPECT_EQ(t.data(0, 4), -0.53);
  EXPECT_EQ(t.data(5, 0), 7.02);
  EXPECT_EQ(t.data(5, 1), 25.0);
  EXPECT_EQ(t.data(5, 2), 1398.0);
  EXPECT_EQ(t.data(5, 3), 1202.0);
  EXPECT_EQ(t.data(5, 5), 0.80);
  EXPECT_EQ(t.line_of_row.front(), 1u);
  EXPECT_EQ(t.line_of_row.back(), 6u);
  EXPECT_TRUE(t.warnings.empty());
  EXPECT_EQ(t.column("6")(4), 0.52);
  EXPECT_NO_THROW(require_increasing_time(t, 0));
}

TEST(ReadTable, Utf8BomAndHeader) {
  const Table t = read_table(kData + "bom_header.csv");
  ASSERT_EQ(t.names, (std::vector<std::string>{"time", "r", "angle"}));
  ASSERT_EQ(t.rows(), 3);
  EXPECT_EQ(t.column("angle")(2), -2.25);
  EXPECT_EQ(t.column("time")(1), 0.01);
  EXPECT_EQ(t.line_of_row[0], 2u);
}

TEST(ReadTable, CrlfSemicolons) {
  const Table t = read_table(kData + "crlf_semicolon.csv");
  ASSERT_EQ(t.names, (std::vector<std::string>{"t", "u", "y"}));
  ASSERT_EQ(t.rows(), 3);
  EXPECT_EQ(t.data(2, 1), -1.0);
  EXPECT_EQ(t.data(2, 2), 3.75);
}

TEST(ReadTable, CommentsAndBlankLinesAnywhere) {
  const Table t = read_table(kData + "comments_blank.tsv");
  ASSERT_EQ(t.names, (std::vector<std::string>{"t", "angle"}));
  ASSERT_EQ(t.rows(), 3);
  EXPECT_EQ(t.data(1, 0), 0.5);
  EXPECT_EQ(t.data(2, 1), 3.0);
  EXPECT_EQ(t.line_of_row, (std::vector<std::size_t>{6, 8, 11}));
}

TEST(ReadTable, WhitespaceAlignedColumns) {
  const Table t = read_table(kData + "whitespace_aligned.txt");
  ASSERT_EQ(t.names, (std::vector<std::string>{"pwm_us", "thrust_mN"}));
  ASSERT_EQ(t.rows(), 3);
  EXPECT_EQ(t.data(2, 0), 1300.0);
  EXPECT_EQ(t.data(2, 1), 1177.20);
}

TEST(ReadTable, QuotedFieldsAndCommaSpace) {
  const Table q = read_table(kData + "quoted.csv");
  ASSERT_EQ(q.names, (std::vector<std::string>{"time", "thrust (mN)"}));
  EXPECT_EQ(q.column("thrust (mN)")(0), 10.5);
  EXPECT_EQ(q.data(1, 1), -3.0);
  const Table c = read_table(kData + "comma_space.csv");
  ASSERT_EQ(c.names, (std::vector<std::string>{"pwm_us", "thrust_mN"}));
  EXPECT_EQ(c.data(1, 1), 392.4);
}

TEST(ReadTable, NumberForms) {
  const Table t = read_table(kData + "number_forms.csv");
  ASSERT_EQ(t.rows(), 4);
  EXPECT_EQ(t.data(0, 0), 1.5);
  EXPECT_EQ(t.data(0, 1), -0.5);
  EXPECT_EQ(t.data(1, 0), 5.0);
  EXPECT_EQ(t.data(1, 1), 1e-3);
  EXPECT_EQ(t.data(2, 0), 100.0);
  EXPECT_EQ(t.data(2, 1), 0.0);  // 1e-400 underflows to 0, as strtod
  EXPECT_TRUE(std::signbit(t.data(3, 0)));
  EXPECT_EQ(t.data(3, 1), 4.9e-324);  // smallest subnormal kept
}

TEST(ReadTable, SingleColumn) {
  const Table t = read_table(kData + "single_column.txt");
  ASSERT_EQ(t.cols(), 1);
  ASSERT_EQ(t.rows(), 3);
  EXPECT_EQ(t.data(1, 0), 1.5);
}

// ---- detection --------------------------------------------------------------------------------

TEST(Detection, DelimitersAreDetected) {
  for (const std::string sep : {",", "\t", ";", " ", "   ", " \t "}) {
    const std::string text = "a" + sep + "b\n1" + sep + "2\n3" + sep + "4\n";
    const Table t = parse(text);
    ASSERT_EQ(t.names, (std::vector<std::string>{"a", "b"})) << "separator '" << sep << "'";
    EXPECT_EQ(t.data(1, 1), 4.0);
  }
}

TEST(Detection, StreamReportsTheDelimiter) {
  EXPECT_EQ(TableStream::from_text("1\t2\n", "x").delimiter(), '\t');
  EXPECT_EQ(TableStream::from_text("1;2\n", "x").delimiter(), ';');
  EXPECT_EQ(TableStream::from_text("1,2\n", "x").delimiter(), ',');
  EXPECT_EQ(TableStream::from_text("1 2\n", "x").delimiter(), ' ');
}

TEST(Detection, ForcedDelimiterRejectsDecimalComma) {
  TableReadOptions o;
  o.delimiter = ';';
  EXPECT_NE(error_of([&] { parse("a;b\n1,5;2\n3;4\n", o); })
                .find("t.csv:2: column 'a' (field 1): '1,5' is not a number"),
            std::string::npos);
  o.delimiter = 'x';
  EXPECT_NE(error_of([&] { parse("1,2\n", o); }).find("unsupported delimiter"), std::string::npos);
}

TEST(Detection, HeaderIsTheFirstLineWithAWord) {
  EXPECT_TRUE(parse("1,2\n3,4\n").names.empty());
  EXPECT_EQ(parse("x,2\n3,4\n").names, (std::vector<std::string>{"x", "2"}));
  // NaN in the first line is data (rejected), not a header.
  EXPECT_NE(error_of([] { parse("nan,2\n3,4\n"); }).find("is not a finite number"),
            std::string::npos);
}

TEST(Detection, CaptureCutAtTheStartGetsTheModalWidth) {
  const std::string text = "0\t1300\t0.5\n1\t2\t3\t4\n5\t6\t7\t8\n9\t10\t11\t12\n";
  EXPECT_EQ(error_of([&] { parse(text); }),
            "t.csv:1: the line has 3 fields but the table has 4 columns");
  const Table t = parse(text, skipping());
  ASSERT_EQ(t.cols(), 4);
  ASSERT_EQ(t.rows(), 3);
  EXPECT_EQ(t.skipped_lines, 1u);
  EXPECT_EQ(t.data(0, 0), 1.0);
}

TEST(Detection, BootMessageBeforeTheHeaderIsABadLine) {
  const std::string text = "MPU6050 ready\nt,r,angle\n0,0,1\n0.01,0,2\n";
  const Table t = parse(text, skipping());
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "r", "angle"}));
  ASSERT_EQ(t.rows(), 2);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_NE(t.warnings[0].find("first at line 1"), std::string::npos) << t.warnings[0];
  EXPECT_NE(error_of([&] { parse(text); }).find("t.csv:1: 'MPU6050 ready' comes before the header"),
            std::string::npos);
}

TEST(Detection, Utf16IsRejected) {
  EXPECT_NE(error_of([] { parse(std::string("\xFF\xFE" "1\0,\0" "2\0", 8)); }).find("UTF-16"),
            std::string::npos);
}

// ---- bad lines --------------------------------------------------------------------------------

TEST(BadLines, NonNumericCellMessage) {
  const std::string text = "time,r,x\n0,0,1\n0.01,0,abc\n";
  EXPECT_EQ(error_of([&] { parse(text); }), "t.csv:3: column 'x' (field 3): 'abc' is not a number");
  EXPECT_EQ(error_of([&] { parse("0,0,1\n0.01,0,abc\n"); }),
            "t.csv:2: field 3: 'abc' is not a number");
}

TEST(BadLines, NanInfOverflowEmpty) {
  EXPECT_EQ(error_of([] { parse("a,b\n1,NaN\n"); }), "t.csv:2: column 'b' (field 2): 'NaN' is not a finite number");
  EXPECT_NE(error_of([] { parse("a,b\n1,-inf\n"); }).find("'-inf' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of([] { parse("a,b\n1,Infinity\n"); }).find("is not a finite number"), std::string::npos);
  EXPECT_NE(error_of([] { parse("a,b\n1,1e999\n"); }).find("'1e999' is out of the range of a double"),
            std::string::npos);
  EXPECT_EQ(error_of([] { parse("a,b,c\n1,,3\n"); }), "t.csv:2: column 'b' (field 2) is empty");
}

TEST(BadLines, WrongFieldCount) {
  EXPECT_EQ(error_of([] { parse("a,b,c\n1,2,3\n1,2\n4,5,6\n"); }),
            "t.csv:3: the line has 2 fields but the header (line 1) has 3 names");
  EXPECT_EQ(error_of([] { parse("1,2,3\n1,2,3,4\n5,6,7\n"); }),
            "t.csv:2: the line has 4 fields but the table has 3 columns");
}

TEST(BadLines, TruncatedLastLine) {
  // A number cut short ("13" for "1300") cannot be told from a whole one: only the field count
  // can show a cut line.
  EXPECT_EQ(parse("0.01\t0\t1300\n0.02\t0\t1302\n0.03\t0\t13").rows(), 3);
  const std::string cut = "0.01\t0\t1300\n0.02\t0\t1302\n0.03\t0";
  EXPECT_EQ(error_of([&] { parse(cut); }),
            "t.csv:3: the line has 2 fields but the table has 3 columns (the last line, cut short?)");
  const Table t = parse(cut, skipping());
  EXPECT_EQ(t.rows(), 2);
  EXPECT_EQ(t.skipped_lines, 1u);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_NE(t.warnings[0].find("skipped 1 malformed line (first at line 3"), std::string::npos)
      << t.warnings[0];
}

TEST(BadLines, GarbageSkippedCountedAndReported) {
  const std::string text =
      "0.01\t0\t1\n0.02\t0\t2\n\xFF\xFE\x01garbage\n0.03\t0\t3\n0.04\t0\t4?\n0.05\t0\t5\n";
  const std::string e = error_of([&] { parse(text); });
  EXPECT_EQ(e, "t.csv:3: the line has 1 field but the table has 3 columns");
  const Table t = parse(text, skipping());
  ASSERT_EQ(t.rows(), 4);
  EXPECT_EQ(t.data(3, 2), 5.0);
  EXPECT_EQ(t.line_of_row, (std::vector<std::size_t>{1, 2, 4, 6}));
  EXPECT_EQ(t.skipped_lines, 2u);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(t.warnings[0],
            "t.csv: skipped 2 malformed lines (first at line 3: the line has 1 field but the table "
            "has 3 columns; 1 with a bad cell, 1 with a wrong number of fields)");
}

TEST(BadLines, BinaryBytesAreEscapedInMessages) {
  const std::string text = std::string("a,b\n1,2\n3,\0\x01\x80z\n", 15);
  EXPECT_EQ(error_of([&] { parse(text); }), "t.csv:3: column 'b' (field 2): '\\x00\\x01\\x80z' is not a number");
}

TEST(BadLines, OverlongLine) {
  TableReadOptions o;
  o.max_line_bytes = 64;
  const std::string text = "1,2\n" + std::string(1000, '7') + "\n3,4\n";
  EXPECT_NE(error_of([&] { parse(text, o); }).find("t.csv:2: the line is longer than 64 bytes"),
            std::string::npos);
  o.skip_bad_lines = true;
  const Table t = parse(text, o);
  ASSERT_EQ(t.rows(), 2);
  EXPECT_EQ(t.data(1, 1), 4.0);
  EXPECT_EQ(t.line_of_row[1], 3u);
}

TEST(BadLines, EmptyHeaderOnlyOnlyComments) {
  EXPECT_EQ(error_of([] { parse(""); }), "t.csv: the file is empty (expected a table of numbers)");
  EXPECT_EQ(error_of([] { parse("\n  \r\n\n"); }),
            "t.csv: the file is empty (expected a table of numbers)");
  EXPECT_EQ(error_of([] { parse("time,angle\n"); }),
            "t.csv: the file has a header (line 1) but no data rows");
  EXPECT_EQ(error_of([] { parse("# a\n% b\n\n"); }),
            "t.csv: the file has only comment and blank lines, no data");
  EXPECT_NE(error_of([] { parse("t,x\nfoo,bar\nbaz,qux\n", skipping()); })
                .find("t.csv: no valid data rows: 2 lines were skipped (first at line 2"),
            std::string::npos);
}

TEST(BadLines, MissingFile) {
  EXPECT_NE(error_of([] { read_table("/nonexistent/x.csv"); })
                .find("/nonexistent/x.csv: cannot open file for reading"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_table("/tmp"); }).find("/tmp: cannot read file"), std::string::npos);
}

// ---- columns ----------------------------------------------------------------------------------

TEST(Columns, ByNameOrNumber) {
  const Table t = parse("time,r,angle\n0,1,2\n");
  EXPECT_EQ(t.column_index("angle"), 2);
  EXPECT_EQ(t.column_index("1"), 0);
  EXPECT_EQ(t.column_index("3"), 2);
  EXPECT_EQ(error_of([&] { t.column_index("speed"); }),
            "t.csv: no column 'speed' (columns: time, r, angle)");
  EXPECT_EQ(error_of([&] { t.column_index("4"); }), "t.csv: no column 4 (columns: time, r, angle)");
  EXPECT_EQ(error_of([&] { t.column_index("0"); }), "t.csv: no column 0 (columns: time, r, angle)");
  EXPECT_EQ(error_of([&] { t.column_index(""); }), "t.csv: no column '' (columns: time, r, angle)");
  const Table n = parse("0,1\n");
  EXPECT_EQ(error_of([&] { n.column_index("time"); }),
            "t.csv: no column 'time' (the file has no header; columns are numbered 1 to 2)");
}

TEST(Columns, HeaderNameWinsOverNumberAndDuplicatesAreAmbiguous) {
  const Table t = parse("2,x,y\n0,1,2\n");  // a header whose first name is "2"
  EXPECT_EQ(t.column_index("2"), 0);
  const Table d = parse("x,y,x\n0,1,2\n");
  EXPECT_NE(error_of([&] { d.column_index("x"); }).find("ambiguous (columns 1 and 3)"),
            std::string::npos);
  EXPECT_EQ(d.column_index("3"), 2);
}

// ---- time -------------------------------------------------------------------------------------

TEST(Time, BackwardsAndRepeatsNameTheLine) {
  const Table b = parse("t,x\n0,1\n0.01,1\n# note\n0.005,1\n");
  EXPECT_EQ(error_of([&] { require_increasing_time(b, 0); }),
            "t.csv:5: time (column 't') goes backwards: 0.005 after 0.01 at line 3; time must be "
            "strictly increasing");
  const Table r = parse("0,1\n0.01,1\n0.01,2\n");
  EXPECT_EQ(error_of([&] { require_increasing_time(r, 0); }),
            "t.csv:3: time (column 1) repeats: 0.01 as at line 2; time must be strictly "
            "increasing");
  EXPECT_NE(error_of([&] { require_increasing_time(r, 5); }).find("out of range"),
            std::string::npos);
  EXPECT_NO_THROW(require_increasing_time(parse("0,1\n"), 0));
}

// Uniform 10 ms samples with rows dropped: the intervals 0.01 → median 0.01 s.
Table with_drops() {
  std::string text = "t,y\n";
  for (int k = 0; k <= 40; ++k) {
    if ((k >= 10 && k <= 12) || k == 30) continue;  // 3 dropped after k = 9, 1 after k = 29
    text += std::to_string(0.01 * k) + "," + std::to_string(2.0 * k) + "\n";
  }
  return parse(text);
}

TEST(Gaps, DetectedWithWhereAndHowMany) {
  const Table t = with_drops();
  const GapReport g = detect_gaps(t, 0);
  EXPECT_NEAR(g.median_interval_s, 0.01, 1e-12);  // decimal text rounding only
  ASSERT_EQ(g.gaps.size(), 2u);
  EXPECT_EQ(g.gaps[0].missing, 3u);
  EXPECT_EQ(g.gaps[0].row, 10);
  EXPECT_EQ(g.gaps[0].line_before, 11u);  // header is line 1, k = 9 is line 11
  EXPECT_EQ(g.gaps[0].line_after, 12u);
  EXPECT_NEAR(g.gaps[0].interval_s, 0.04, 1e-12);
  EXPECT_EQ(g.gaps[1].missing, 1u);
  EXPECT_EQ(g.missing_samples, 4u);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_NE(g.warnings[0].find("2 gaps in column 't'"), std::string::npos) << g.warnings[0];
  EXPECT_NE(g.warnings[0].find("4 samples missing in total"), std::string::npos);
  EXPECT_NE(g.warnings[0].find("lines 11-12"), std::string::npos);
}

TEST(Gaps, NoneInUniformDataAndJitterBelowThreshold) {
  // 1.4 × the median is not a gap at ratio 1.5.
  const GapReport g = detect_gaps(parse("0,0\n1,0\n2,0\n3.4,0\n4.4,0\n5.4,0\n"), 0);
  EXPECT_TRUE(g.gaps.empty());
  EXPECT_TRUE(g.warnings.empty());
  GapOptions o;
  o.ratio = 1.3;
  EXPECT_EQ(detect_gaps(parse("0,0\n1,0\n2,0\n3.4,0\n4.4,0\n5.4,0\n"), 0, o).gaps.size(), 1u);
  o.ratio = 1.0;
  EXPECT_THROW(detect_gaps(with_drops(), 0, o), InputError);
  EXPECT_THROW(detect_gaps(parse("0,1\n"), 0), InputError);
  EXPECT_THROW(detect_gaps(parse("0,1\n0,2\n"), 0), InputError);  // not increasing
}

TEST(Resample, OnlyWhenAskedAndLinear) {
  // y = 2k at t = 0.01k: linear, so interpolation across the gaps must give y = 200 t.
  const Table t = with_drops();
  EXPECT_EQ(t.rows(), 37);  // read_table never fills gaps
  const Table r = resample_uniform(t, 0);
  ASSERT_EQ(r.rows(), 41);
  for (Eigen::Index k = 0; k < r.rows(); ++k) {
    EXPECT_NEAR(r.data(k, 0), 0.01 * static_cast<double>(k), 1e-12);
    // Linear interpolation of exactly linear data: exact up to rounding of a few operations
    // on values ≤ 80.
    EXPECT_NEAR(r.data(k, 1), 200.0 * r.data(k, 0), 1e-9);
  }
  EXPECT_EQ(r.names, t.names);
  EXPECT_EQ(r.line_of_row[11], 11u);  // t = 0.11 s lies in the gap after line 11

  ResampleOptions o;
  o.dt_s = 0.025;
  const Table c = resample_uniform(t, 0, o);
  ASSERT_EQ(c.rows(), 17);  // 0, 0.025, ..., 0.4
  EXPECT_NEAR(c.data(16, 0), 0.4, 1e-12);
  EXPECT_NEAR(c.data(3, 1), 200.0 * 0.075, 1e-9);
  o.dt_s = -1.0;
  EXPECT_THROW(resample_uniform(t, 0, o), InputError);
  o.dt_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(resample_uniform(t, 0, o), InputError);
  o.dt_s = 1e-12;
  EXPECT_NE(error_of([&] { resample_uniform(t, 0, o); }).find("more than"), std::string::npos);
}

TEST(Resample, NonUniformToUniform) {
  // y = t² sampled at uneven times; interpolated values lie on the chords.
  const Table t = parse("t,y\n0,0\n1,1\n3,9\n4,16\n");
  ResampleOptions o;
  o.dt_s = 0.5;
  const Table r = resample_uniform(t, 0, o);
  ASSERT_EQ(r.rows(), 9);
  EXPECT_DOUBLE_EQ(r.data(1, 1), 0.5);   // chord 0..1
  EXPECT_DOUBLE_EQ(r.data(4, 1), 5.0);   // t = 2, chord 1..9
  EXPECT_DOUBLE_EQ(r.data(7, 1), 12.5);  // t = 3.5, chord 9..16
  EXPECT_DOUBLE_EQ(r.data(8, 1), 16.0);
}

// ---- streaming --------------------------------------------------------------------------------

TEST(Stream, PiecesOfAnySizeGiveTheSameTable) {
  const std::string text =
      "\xEF\xBB\xBF# log\r\nt;a;b\r\n0;1;2\r\n\r\n0.5;+3;-.25\r\nbad;line\r\n1;5;6";
  TableReadOptions o = skipping();
  const Table whole = parse(text, o);
  for (std::size_t chunk : {1, 2, 3, 5, 7, 11, 64}) {
    TableStream s = TableStream::from_text(text, "t.csv", o, chunk);
    EXPECT_EQ(s.names(), whole.names);
    Eigen::Index r = 0;
    while (s.next()) {
      ASSERT_LT(r, whole.rows());
      for (std::size_t c = 0; c < s.columns(); ++c)
        EXPECT_EQ(s.row()[c], whole.data(r, static_cast<Eigen::Index>(c))) << chunk;
      EXPECT_EQ(s.line(), whole.line_of_row[static_cast<std::size_t>(r)]);
      ++r;
    }
    EXPECT_EQ(r, whole.rows());
    EXPECT_EQ(s.warnings(), whole.warnings);
  }
  EXPECT_EQ(whole.rows(), 3);
  EXPECT_EQ(whole.skipped_lines, 1u);
}

TEST(Stream, ForEachRowOverAFileLargerThanTheBuffer) {
  // ~3.4 MB: several 1 MiB buffer refills, lines across refill boundaries.
  std::string text;
  const int n = 100000;
  double expected_sum = 0.0;
  for (int k = 0; k < n; ++k) {
    text += std::to_string(k) + "\t25\t1300\t1300\t-0.5\t" + std::to_string(k % 7) + "\r\n";
    expected_sum += k % 7;
  }
  const TempFile f(text, "big.tsv");
  double sum = 0.0;
  std::size_t last_line = 0;
  const StreamSummary s = for_each_row(f.path, {}, [&](std::span<const double> v, std::size_t line) {
    ASSERT_EQ(v.size(), 6u);
    ASSERT_EQ(v[0], static_cast<double>(line - 1));
    sum += v[5];
    last_line = line;
  });
  EXPECT_EQ(s.rows, static_cast<std::size_t>(n));
  EXPECT_EQ(s.columns, 6u);
  EXPECT_EQ(sum, expected_sum);
  EXPECT_EQ(last_line, static_cast<std::size_t>(n));
  const Table t = read_table(f.path);
  EXPECT_EQ(t.rows(), n);
}

TEST(Stream, ErrorsAtTheEndWhenNothingValid) {
  TableStream s = TableStream::from_text("x,y\n", "t.csv");
  EXPECT_EQ(s.names().size(), 2u);
  EXPECT_EQ(error_of([&] { s.next(); }), "t.csv: the file has a header (line 1) but no data rows");
}

}  // namespace
}  // namespace quadlab::io

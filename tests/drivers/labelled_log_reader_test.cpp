// Tests of the labelled-log reader and writer: layout tolerance, malformed
// rows (skipped, counted, reported with file and line), gzip, streaming of
// large inputs and writer -> reader round trips.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/log/labelled_log.hpp"

namespace kinema::log {
namespace {

namespace fs = std::filesystem;

constexpr double kFloatTolerance = 1e-5;
constexpr std::size_t kDefaultSinkShown = 20;
constexpr std::size_t kReaderBufferBytes = 256 * 1024;

/// A row with its text cells copied, so it outlives the reader's buffer.
struct Row {
  LogRow row;
  std::string t_text, label, event;
};

struct Capture {
  std::vector<std::string> messages;
  void attach(LabelledLogReader& reader) {
    reader.set_diagnostic_sink([this](const std::string& m) { messages.push_back(m); });
  }
};

std::vector<Row> read_all(LabelledLogReader& reader) {
  std::vector<Row> rows;
  LogRow r;
  while (reader.next(r)) {
    rows.push_back({r, std::string(r.t_text), std::string(r.label), std::string(r.event)});
  }
  return rows;
}

std::vector<Row> read_memory(const std::string& text, Capture& capture, LabelledLogReader& reader,
                             const std::string& name = "mem.csv") {
  capture.attach(reader);
  EXPECT_TRUE(reader.open_memory(text, name)) << reader.error();
  return read_all(reader);
}

std::string gzip_bytes(const std::string& plain, const fs::path& path) {
  gzFile gz = gzopen(path.string().c_str(), "wb");
  EXPECT_NE(gz, nullptr);
  EXPECT_EQ(gzwrite(gz, plain.data(), static_cast<unsigned>(plain.size())), static_cast<int>(plain.size()));
  EXPECT_EQ(gzclose(gz), Z_OK);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("kinema_log_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path operator/(const std::string& name) const { return dir_ / name; }

 private:
  fs::path dir_;
};

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

const char kBroadLike[] =
    "# format: kinema-log 1\n"
    "# dataset: broad\n"
    "t,ax,ay,az,gx,gy,gz,mx,my,mz,true_qw,true_qx,true_qy,true_qz,true_moving\n"
    "0.000000,-0.2362,-0.3632,9.9193,-0.00106,-0.00426,0.00533,0.223,15.822,-38.338,0.999702,-0.019562,0.012252,-0.007906,0\n"
    "0.003500,-0.2362,-0.3298,9.8997,-0.00106,0.00213,0.00746,0.223,15.822,-38.338,0.999702,-0.019411,0.012379,-0.008061,1\n"
    "0.007000,-0.2362,-0.3681,9.9291,0.00000,0.00000,0.00639,0.223,15.822,-38.338,0.999703,-0.019260,0.012506,-0.008216,\n";

TEST(LabelledLogReader, ReadsBroadLikeRows) {
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory(kBroadLike, capture, reader);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(capture.messages.empty());
  EXPECT_TRUE(reader.has_gyro());
  EXPECT_TRUE(reader.has_mag());
  EXPECT_TRUE(reader.has_truth());
  const LogRow& r = rows[1].row;
  EXPECT_EQ(r.line, 5u);
  EXPECT_EQ(r.t_us, 3500);
  EXPECT_DOUBLE_EQ(r.t_s, 0.0035);
  EXPECT_TRUE(r.has_accel && r.has_gyro && r.has_mag && r.has_truth);
  EXPECT_FALSE(r.has_pressure);
  EXPECT_NEAR(r.accel_mps2.y, -0.3298, kFloatTolerance);
  EXPECT_NEAR(r.gyro_rps.z, 0.00746, kFloatTolerance);
  EXPECT_NEAR(r.mag_ut.y, 15.822, kFloatTolerance);
  EXPECT_NEAR(r.true_q.w, 0.999702, kFloatTolerance);
  EXPECT_NEAR(r.true_q.z, -0.008061, kFloatTolerance);
  EXPECT_EQ(rows[0].row.true_moving, 0);
  EXPECT_EQ(rows[1].row.true_moving, 1);
  EXPECT_EQ(rows[2].row.true_moving, -1);
  EXPECT_EQ(reader.stats().rows, 3u);
  EXPECT_EQ(reader.stats().skipped, 0u);
  EXPECT_EQ(reader.summary(), "mem.csv: 3 rows read, 0 skipped");
}

TEST(LabelledLogReader, ColumnsInAnyOrderAndUnknownOnesIgnored) {
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory(
      "az,temperature,event,t,ay,label,ax,extra\n"
      "3.5,21.0,step,10.25,2.5,walking,1.5,x\n"
      "-3,22.0,,10.5,-2,,-1,\n",
      capture, reader);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(capture.messages.empty());
  EXPECT_FALSE(reader.has_gyro());
  EXPECT_TRUE(reader.has_column("temperature"));
  EXPECT_FALSE(reader.has_column("gx"));
  EXPECT_EQ(reader.columns().size(), 8u);
  EXPECT_EQ(reader.columns()[3], "t");
  const LogRow& r = rows[0].row;
  EXPECT_EQ(r.t_us, 10250000);
  EXPECT_FLOAT_EQ(r.accel_mps2.x, 1.5f);
  EXPECT_FLOAT_EQ(r.accel_mps2.y, 2.5f);
  EXPECT_FLOAT_EQ(r.accel_mps2.z, 3.5f);
  EXPECT_FALSE(r.has_gyro);
  EXPECT_EQ(rows[0].label, "walking");
  EXPECT_EQ(rows[0].event, "step");
  EXPECT_EQ(rows[1].label, "");
  EXPECT_EQ(rows[1].event, "");
  EXPECT_FLOAT_EQ(rows[1].row.accel_mps2.x, -1.0f);
}

TEST(LabelledLogReader, EmptyCellsMeanNoValue) {
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory(
      "t,ax,ay,az,gx,gy,gz,p\n"
      "0.00,1,2,3,0.1,0.2,0.3,\n"
      "0.01,,,,,,,1013.25\n"
      "0.02,4,5,6,,,,\n",
      capture, reader);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(capture.messages.empty());
  EXPECT_TRUE(rows[0].row.has_accel && rows[0].row.has_gyro);
  EXPECT_FALSE(rows[0].row.has_pressure);
  EXPECT_FALSE(rows[1].row.has_accel || rows[1].row.has_gyro);
  EXPECT_TRUE(rows[1].row.has_pressure);
  EXPECT_DOUBLE_EQ(rows[1].row.pressure_hpa, 1013.25);
  EXPECT_TRUE(rows[2].row.has_accel);
  EXPECT_FALSE(rows[2].row.has_gyro);
  EXPECT_FLOAT_EQ(rows[2].row.accel_mps2.z, 6.0f);
}

TEST(LabelledLogReader, MetadataParsed) {
  LabelledLogReader reader;
  Capture capture;
  read_memory(
      "# format: kinema-log 1\n"
      "#   subject :  s01  \n"
      "# a free comment without a colon\n"
      "\n"
      "# licence: CC BY 4.0 (see: somewhere)\n"
      "t,ax,ay,az\n"
      "0,0,0,9.81\n",
      capture, reader);
  ASSERT_EQ(reader.metadata().size(), 3u);
  EXPECT_EQ(reader.metadata()[0].first, "format");
  EXPECT_EQ(reader.meta("format"), "kinema-log 1");
  EXPECT_EQ(reader.meta("subject"), "s01");
  EXPECT_EQ(reader.meta("licence"), "CC BY 4.0 (see: somewhere)");
  EXPECT_EQ(reader.meta("device", "unknown"), "unknown");
}

TEST(LabelledLogReader, TimeTextIsTheExactCell) {
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory("t,ax,ay,az\n0.003,1,2,3\n1.50000,1,2,3\n2e1,1,2,3\n", capture, reader);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].t_text, "0.003");
  EXPECT_EQ(rows[0].row.t_us, 3000);
  EXPECT_EQ(rows[1].t_text, "1.50000");
  EXPECT_EQ(rows[2].t_text, "2e1");
  EXPECT_EQ(rows[2].row.t_us, 20000000);
}

TEST(LabelledLogReader, CrlfBlankLinesAndFinalLineWithoutNewline) {
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory("# k: v\r\nt,ax,ay,az,label\r\n\r\n0,1,2,3,sit\r\n   \n1,4,5,6,stand", capture, reader);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(capture.messages.empty());
  EXPECT_EQ(reader.meta("k"), "v");
  EXPECT_EQ(reader.columns().back(), "label");
  EXPECT_EQ(rows[0].label, "sit");
  EXPECT_EQ(rows[1].label, "stand");
  EXPECT_EQ(rows[1].row.line, 6u);
  EXPECT_FLOAT_EQ(rows[1].row.accel_mps2.z, 6.0f);
}

TEST(LabelledLogReader, AUtf8ByteOrderMarkIsNotPartOfTheFirstLine) {
  // Spreadsheet exports write one; the metadata key, or the `t` of a log
  // without metadata, must read as without it. Only at the start of the input.
  for (const std::string& first : {std::string("# k: v\n"), std::string()}) {
    LabelledLogReader reader;
    Capture capture;
    const auto rows = read_memory("\xEF\xBB\xBF" + first + "t,ax,ay,az\n0,1,2,3\n1,4,5,6\n", capture, reader);
    ASSERT_EQ(rows.size(), 2u) << reader.error();
    EXPECT_TRUE(capture.messages.empty());
    if (!first.empty()) {
      EXPECT_EQ(reader.meta("k"), "v");
    }
    EXPECT_EQ(reader.columns().front(), "t");
  }
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory("t,ax,ay,az\n0,1,2,3\n\xEF\xBB\xBF" "1,4,5,6\n", capture, reader);
  EXPECT_EQ(rows.size(), 1u);
  EXPECT_EQ(reader.stats().skipped, 1u);
}

struct MalformedCase {
  const char* what;
  const char* bad_line;
  const char* reason;  ///< expected in the message
};

void PrintTo(const MalformedCase& c, std::ostream* os) { *os << c.what; }

class Malformed : public ::testing::TestWithParam<MalformedCase> {};

// Line 1 header, lines 2-3 good, line 4 the bad one, lines 5-6 good.
TEST_P(Malformed, RowSkippedCountedReportedAndNeighboursKept) {
  const MalformedCase& c = GetParam();
  const std::string text = std::string("t,ax,ay,az,gx,gy,gz,true_moving\n") +
                           "1.0,1,2,3,0.1,0.2,0.3,0\n"
                           "2.0,1,2,3,0.1,0.2,0.3,1\n" +
                           c.bad_line + "\n" +
                           "3.0,1,2,3,0.1,0.2,0.3,\n"
                           "4.0,1,2,3,,,,0\n";
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory(text, capture, reader, "bad.csv");
  ASSERT_EQ(rows.size(), 4u) << c.what;
  EXPECT_EQ(rows[0].row.line, 2u);
  EXPECT_EQ(rows[1].row.line, 3u);
  EXPECT_EQ(rows[2].row.line, 5u);
  EXPECT_EQ(rows[3].row.line, 6u);
  EXPECT_EQ(rows[2].row.t_us, 3000000);
  EXPECT_EQ(reader.stats().rows, 4u);
  EXPECT_EQ(reader.stats().skipped, 1u);
  ASSERT_EQ(capture.messages.size(), 1u) << c.what;
  const std::string& m = capture.messages[0];
  EXPECT_EQ(m.rfind("bad.csv:4: ", 0), 0u) << m;
  EXPECT_NE(m.find(c.reason), std::string::npos) << m;
  EXPECT_NE(reader.summary().find("1 skipped (first at line 4: "), std::string::npos) << reader.summary();
  EXPECT_TRUE(reader.error().empty());
}

INSTANTIATE_TEST_SUITE_P(
    LabelledLogReader, Malformed,
    ::testing::Values(
        MalformedCase{"too few cells", "2.5,1,2,3,0.1,0.2", "too few cells"},
        MalformedCase{"too many cells", "2.5,1,2,3,0.1,0.2,0.3,0,9", "too many cells"},
        MalformedCase{"letters", "2.5,abc,2,3,0.1,0.2,0.3,0", "unparsable number (ax: \"abc\")"},
        MalformedCase{"trailing junk", "2.5,1,2,3x,0.1,0.2,0.3,0", "unparsable number (az"},
        MalformedCase{"nan", "2.5,1,nan,3,0.1,0.2,0.3,0", "not a finite number (ay"},
        MalformedCase{"inf", "2.5,1,2,3,inf,0.2,0.3,0", "not a finite number (gx"},
        MalformedCase{"-inf time", "-inf,1,2,3,0.1,0.2,0.3,0", "not a finite number (t"},
        MalformedCase{"huge", "2.5,1,2,3,0.1,1e999,0.3,0", "out of range"},
        MalformedCase{"beyond float", "2.5,1,2,3,0.1,1e300,0.3,0", "out of range"},
        MalformedCase{"incomplete group", "2.5,1,2,3,0.1,,0.3,0", "incomplete column group (gyro: 2 of 3"},
        MalformedCase{"time backwards", "1.5,1,2,3,0.1,0.2,0.3,0", "time goes backwards"},
        MalformedCase{"time repeats", "2.0,1,2,3,0.1,0.2,0.3,0", "time repeats"},
        MalformedCase{"missing t", ",1,2,3,0.1,0.2,0.3,0", "missing t"},
        MalformedCase{"bad moving", "2.5,1,2,3,0.1,0.2,0.3,2", "true_moving"},
        MalformedCase{"lone comma", ",", "too few cells"}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) {
      std::string name = info.param.what;
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

TEST(LabelledLogReader, OpenFailsWithoutHeaderOrT) {
  const struct {
    const char* text;
    const char* error;
  } cases[] = {
      {"", "empty input"},
      {"\n\n", "empty input"},
      {"# format: kinema-log 1\n# a: b\n", "no header"},
      {"ax,ay,az\n1,2,3\n", "no `t` column"},
      {"time,ax\n1,2\n", "no `t` column"},
      {"t,ax,ay,az,ax\n", "duplicate column"},
  };
  for (const auto& c : cases) {
    LabelledLogReader reader;
    EXPECT_FALSE(reader.open_memory(c.text, "x.csv")) << c.text;
    EXPECT_NE(reader.error().find(c.error), std::string::npos) << reader.error();
    EXPECT_EQ(reader.error().rfind("x.csv", 0), 0u) << reader.error();
    LogRow row;
    EXPECT_FALSE(reader.next(row));
  }
}

TEST(LabelledLogReader, OpenFailsOnMissingFile) {
  LabelledLogReader reader;
  EXPECT_FALSE(reader.open("/nonexistent/dir/log.csv"));
  EXPECT_NE(reader.error().find("/nonexistent/dir/log.csv"), std::string::npos);
  EXPECT_NE(reader.error().find("cannot open"), std::string::npos);
}

TEST(LabelledLogReader, ADirectoryGivenAsTheFileSaysSo) {
  // fopen() takes a directory for reading; the first read fails with EISDIR,
  // which the message must say rather than a bare "read error".
  LabelledLogReader reader;
  const std::string dir = fs::temp_directory_path().string();
  EXPECT_FALSE(reader.open(dir));
  EXPECT_EQ(reader.error().rfind(dir, 0), 0u) << reader.error();
  EXPECT_NE(reader.error().find("Is a directory"), std::string::npos) << reader.error();
}

TEST(LabelledLogReader, HeaderWithIncompleteGroupDropsThatGroup) {
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory("t,ax,ay,az,gx,gy\n0,1,2,3,4,5\n1,1,2,3,,\n", capture, reader);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FALSE(reader.has_gyro());
  EXPECT_FALSE(rows[0].row.has_gyro);
  EXPECT_TRUE(rows[0].row.has_accel);
  ASSERT_EQ(capture.messages.size(), 1u);
  EXPECT_NE(capture.messages[0].find("mem.csv:1: incomplete column group in the header"), std::string::npos)
      << capture.messages[0];
}

/// Rows whose every value derives from the index, to catch buffer-boundary slips.
std::string numbered_log(int rows) {
  std::string text = "# format: kinema-log 1\nt,ax,ay,az,gx,gy,gz,label\n";
  char line[160];
  for (int i = 0; i < rows; ++i) {
    std::snprintf(line, sizeof line, "%d.%06d,%d.25,-%d.5,9.81,0.001,0.002,%d,lbl%d\n", i / 1000,
                  (i % 1000) * 1000, i % 97, i % 13, i, i % 7);
    text += line;
  }
  return text;
}

void expect_numbered_rows(const std::vector<Row>& rows, int count) {
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const LogRow& r = rows[static_cast<std::size_t>(i)].row;
    ASSERT_EQ(r.t_us, static_cast<int64_t>(i) * 1000) << i;
    ASSERT_FLOAT_EQ(r.accel_mps2.x, static_cast<float>(i % 97) + 0.25f) << i;
    ASSERT_FLOAT_EQ(r.accel_mps2.y, -(static_cast<float>(i % 13) + 0.5f)) << i;
    ASSERT_FLOAT_EQ(r.gyro_rps.z, static_cast<float>(i)) << i;
    ASSERT_EQ(rows[static_cast<std::size_t>(i)].label, "lbl" + std::to_string(i % 7)) << i;
  }
}

TEST(LabelledLogReader, GzipAndPlainGiveIdenticalRows) {
  TempDir dir;
  constexpr int kRows = 20000;
  const std::string plain = numbered_log(kRows);
  write_file(dir / "log.csv", plain);
  const std::string gz = gzip_bytes(plain, dir / "log.csv.gz");
  ASSERT_EQ(static_cast<unsigned char>(gz[0]), 0x1f);

  LabelledLogReader a, b, c;
  ASSERT_TRUE(a.open((dir / "log.csv").string())) << a.error();
  ASSERT_TRUE(b.open((dir / "log.csv.gz").string())) << b.error();
  ASSERT_TRUE(c.open_memory(gz, "gz-in-memory"));
  const auto ra = read_all(a), rb = read_all(b), rc = read_all(c);
  expect_numbered_rows(ra, kRows);
  ASSERT_EQ(rb.size(), ra.size());
  ASSERT_EQ(rc.size(), ra.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    ASSERT_EQ(ra[i].t_text, rb[i].t_text);
    ASSERT_EQ(ra[i].row.line, rb[i].row.line);
    ASSERT_EQ(ra[i].row.accel_mps2.x, rb[i].row.accel_mps2.x);
    ASSERT_EQ(ra[i].row.gyro_rps.z, rc[i].row.gyro_rps.z);
    ASSERT_EQ(ra[i].label, rc[i].label);
  }
  EXPECT_TRUE(b.error().empty()) << b.error();
  EXPECT_EQ(b.meta("format"), "kinema-log 1");
}

TEST(LabelledLogReader, GzipNamedCsvIsRecognisedByMagic) {
  TempDir dir;
  const std::string gz = gzip_bytes(kBroadLike, dir / "tmp.gz");
  write_file(dir / "misnamed.csv", gz);
  LabelledLogReader reader;
  ASSERT_TRUE(reader.open((dir / "misnamed.csv").string())) << reader.error();
  EXPECT_EQ(read_all(reader).size(), 3u);
}

TEST(LabelledLogReader, ConcatenatedGzipMembersReadAsOne) {
  TempDir dir;
  const std::string header = "t,ax,ay,az\n";
  const std::string joined = gzip_bytes(header + "0,1,2,3\n", dir / "a.gz") + gzip_bytes("1,4,5,6\n", dir / "b.gz");
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory(joined, capture, reader);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FLOAT_EQ(rows[1].row.accel_mps2.z, 6.0f);
  EXPECT_TRUE(reader.error().empty());
}

TEST(LabelledLogReader, TruncatedAndCorruptGzipEndWithError) {
  TempDir dir;
  const std::string gz = gzip_bytes(numbered_log(5000), dir / "x.gz");
  {
    LabelledLogReader reader;
    ASSERT_TRUE(reader.open_memory(gz.substr(0, gz.size() / 2), "cut.gz"));
    const auto rows = read_all(reader);
    EXPECT_GT(rows.size(), 0u);
    EXPECT_LT(rows.size(), 5000u);
    EXPECT_NE(reader.error().find("truncated gzip"), std::string::npos) << reader.error();
    EXPECT_NE(reader.summary().find("error"), std::string::npos);
  }
  {
    std::string broken = gz;
    for (std::size_t i = broken.size() / 3; i < broken.size() / 3 + 64; ++i) broken[i] = static_cast<char>(i * 7);
    LabelledLogReader reader;
    reader.set_diagnostic_sink(nullptr);
    ASSERT_TRUE(reader.open_memory(broken, "broken.gz"));
    const auto rows = read_all(reader);
    EXPECT_LT(rows.size(), 5000u);
    EXPECT_FALSE(reader.error().empty());
  }
}

TEST(LabelledLogReader, LargeFileStreams) {
  TempDir dir;
  constexpr int kRows = 60000;  // about 3 MB: many buffer refills
  const std::string plain = numbered_log(kRows);
  ASSERT_GT(plain.size(), 1u << 20);
  write_file(dir / "big.csv", plain);
  LabelledLogReader reader;
  ASSERT_TRUE(reader.open((dir / "big.csv").string()));
  expect_numbered_rows(read_all(reader), kRows);
  EXPECT_EQ(reader.stats().skipped, 0u);
}

TEST(LabelledLogReader, OverlongLineSkippedAndReported) {
  std::string text = "t,ax,ay,az\n0,1,2,3\n1,";
  text.append(kReaderBufferBytes * 2, '7');
  text += ",2,3\n2,4,5,6\n3,";
  text.append(kReaderBufferBytes + 5, '8');  // final line, no newline
  LabelledLogReader reader;
  Capture capture;
  const auto rows = read_memory(text, capture, reader);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].row.line, 4u);
  EXPECT_FLOAT_EQ(rows[1].row.accel_mps2.x, 4.0f);
  EXPECT_EQ(reader.stats().skipped, 2u);
  ASSERT_EQ(capture.messages.size(), 2u);
  EXPECT_EQ(capture.messages[0].rfind("mem.csv:3: line too long", 0), 0u) << capture.messages[0];
  EXPECT_EQ(capture.messages[1].rfind("mem.csv:5: line too long", 0), 0u) << capture.messages[1];
}

TEST(LabelledLogReader, DefaultSinkShowsTwentyThenCounts) {
  std::string text = "t,ax,ay,az\n0,1,2,3\n";
  constexpr int kBad = 25;
  for (int i = 0; i < kBad; ++i) text += "0,1,2,3\n";  // all repeat t = 0
  text += "1,1,2,3\n";
  LabelledLogReader reader;
  ASSERT_TRUE(reader.open_memory(text, "rep.csv"));
  ::testing::internal::CaptureStderr();
  const auto rows = read_all(reader);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(rows.size(), 2u);
  EXPECT_EQ(reader.stats().skipped, static_cast<uint64_t>(kBad));
  std::size_t lines = 0;
  for (char ch : err) lines += ch == '\n' ? 1 : 0;
  EXPECT_EQ(lines, kDefaultSinkShown);
  EXPECT_EQ(err.rfind("rep.csv:3: time repeats", 0), 0u) << err;
  EXPECT_EQ(reader.summary(), "rep.csv: 2 rows read, 25 skipped (first at line 3: time repeats)");
}

TEST(LabelledLogReader, ThrowingSinkDoesNotEscape) {
  LabelledLogReader reader;
  reader.set_diagnostic_sink([](const std::string&) { throw std::runtime_error("sink"); });
  ASSERT_TRUE(reader.open_memory("t,ax,ay,az\n0,1,2,3\nx,1,2,3\n1,1,2,3\n"));
  std::vector<Row> rows;
  EXPECT_NO_THROW(rows = read_all(reader));
  EXPECT_EQ(rows.size(), 2u);
  EXPECT_EQ(reader.stats().skipped, 1u);
}

TEST(LabelledLogReader, ReopenResetsState) {
  LabelledLogReader reader;
  reader.set_diagnostic_sink(nullptr);
  ASSERT_TRUE(reader.open_memory("# a: 1\nt,ax,ay,az\n5,1,2,3\n4,1,2,3\n", "one"));
  read_all(reader);
  EXPECT_EQ(reader.stats().skipped, 1u);
  ASSERT_TRUE(reader.open_memory("t,label\n1,x\n", "two"));
  EXPECT_EQ(reader.name(), "two");
  EXPECT_TRUE(reader.metadata().empty());
  EXPECT_EQ(reader.stats().skipped, 0u);
  const auto rows = read_all(reader);
  ASSERT_EQ(rows.size(), 1u);  // t = 1 is not "before 5": the previous file is forgotten
  EXPECT_EQ(rows[0].label, "x");
}

LogRow full_row(int i, std::vector<std::string>& texts) {
  LogRow r;
  r.t_s = 100.0 + i * 0.0025;
  r.has_accel = true;
  r.accel_mps2 = {0.125f * i, -9.80665f, 1e-4f};
  r.has_gyro = i % 2 == 0;
  r.gyro_rps = {0.001234f, -3.14159f, 1.5e-6f};
  r.has_mag = i % 3 == 0;
  r.mag_ut = {22.5f, -1.0f, -40.25f};
  r.has_pressure = i % 4 == 0;
  r.pressure_hpa = 1013.2504 - i * 0.01;
  r.has_truth = true;
  r.true_q = Quat{0.5f, -0.5f, 0.5f, -0.5f};
  r.true_moving = i % 3 - 1;
  texts.push_back(i % 5 == 0 ? "" : "walk_" + std::to_string(i % 2));
  r.label = texts.back();
  r.event = i % 10 == 0 ? "step" : "";
  return r;
}

void round_trip(const std::string& path) {
  constexpr int kRows = 500;
  LogColumns all;
  all.mag = all.pressure = all.truth = all.moving = all.label = all.event = true;
  std::vector<std::string> texts;
  texts.reserve(kRows);
  std::vector<LogRow> written;
  {
    LabelledLogWriter writer;
    ASSERT_TRUE(writer.open(path, all, {{"format", "ignored"}, {"dataset", "test"}, {"rate_hz", "400"}}))
        << writer.error();
    for (int i = 0; i < kRows; ++i) {
      written.push_back(full_row(i, texts));
      ASSERT_TRUE(writer.write(written.back())) << writer.error();
    }
    ASSERT_TRUE(writer.close()) << writer.error();
  }
  LabelledLogReader reader;
  Capture capture;
  capture.attach(reader);
  ASSERT_TRUE(reader.open(path)) << reader.error();
  ASSERT_EQ(reader.metadata().size(), 3u);
  EXPECT_EQ(reader.metadata()[0], (std::pair<std::string, std::string>{"format", "kinema-log 1"}));
  EXPECT_EQ(reader.meta("rate_hz"), "400");
  const std::vector<std::string> expected_columns = {
      "t",  "ax", "ay", "az", "gx", "gy", "gz", "mx", "my", "mz", "p",
      "true_qw", "true_qx", "true_qy", "true_qz", "true_moving", "label", "event"};
  EXPECT_EQ(reader.columns(), expected_columns);
  const auto rows = read_all(reader);
  EXPECT_TRUE(capture.messages.empty()) << capture.messages.front();
  ASSERT_EQ(rows.size(), written.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const LogRow& w = written[i];
    const LogRow& r = rows[i].row;
    ASSERT_EQ(r.t_us, std::llround(w.t_s * 1e6)) << i;
    ASSERT_EQ(r.has_gyro, w.has_gyro) << i;
    ASSERT_EQ(r.has_mag, w.has_mag) << i;
    ASSERT_EQ(r.has_pressure, w.has_pressure) << i;
    ASSERT_NEAR(r.accel_mps2.x, w.accel_mps2.x, 1e-6 * std::fabs(w.accel_mps2.x) + 1e-9) << i;
    ASSERT_NEAR(r.accel_mps2.y, w.accel_mps2.y, 1e-5) << i;
    ASSERT_NEAR(r.accel_mps2.z, w.accel_mps2.z, 1e-9) << i;
    if (w.has_gyro) {
      ASSERT_NEAR(r.gyro_rps.z, w.gyro_rps.z, 1e-11) << i;
    }
    if (w.has_mag) {
      ASSERT_FLOAT_EQ(r.mag_ut.z, w.mag_ut.z) << i;
    }
    if (w.has_pressure) {
      ASSERT_NEAR(r.pressure_hpa, w.pressure_hpa, 1e-4) << i;
    }
    ASSERT_FLOAT_EQ(r.true_q.x, w.true_q.x) << i;
    ASSERT_EQ(r.true_moving, w.true_moving) << i;
    ASSERT_EQ(rows[i].label, w.label) << i;
    ASSERT_EQ(rows[i].event, w.event) << i;
  }
}

TEST(LabelledLogWriter, RoundTripPlain) {
  TempDir dir;
  round_trip((dir / "rt.csv").string());
}

TEST(LabelledLogWriter, RoundTripGzip) {
  TempDir dir;
  const fs::path path = dir / "rt.csv.gz";
  round_trip(path.string());
  std::ifstream in(path, std::ios::binary);
  ASSERT_EQ(in.get(), 0x1f);
  ASSERT_EQ(in.get(), 0x8b);
}

TEST(LabelledLogWriter, OnlyEnabledColumnsAndExactText) {
  TempDir dir;
  const fs::path path = dir / "small.csv";
  LogColumns cols;
  cols.gyro = false;
  cols.pressure = true;
  {
    LabelledLogWriter writer;
    ASSERT_TRUE(writer.open(path.string(), cols, {{"subject", "s01"}}));
    LogRow r;
    r.t_s = 1.5;
    r.has_accel = true;
    r.accel_mps2 = {0.0f, 1.25f, 9.81f};
    r.has_gyro = true;  // column off: not written
    ASSERT_TRUE(writer.write(r));
    LogRow p;
    p.t_s = 1.52;
    p.has_pressure = true;
    p.pressure_hpa = 954.52441;
    ASSERT_TRUE(writer.write(p));
    ASSERT_TRUE(writer.close());
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(),
            "# format: kinema-log 1\n# subject: s01\nt,ax,ay,az,p\n"
            "1.500000,0,1.25,9.81,\n1.520000,,,,954.5244\n");
}

TEST(LabelledLogWriter, RefusesRowsTheReaderWouldReject) {
  TempDir dir;
  LogColumns cols;
  cols.label = true;
  LabelledLogWriter writer;
  EXPECT_FALSE(writer.write(LogRow{}));  // not open
  EXPECT_FALSE(writer.open((dir / "m.csv").string(), cols, {{"bad\nkey", "v"}}));
  ASSERT_TRUE(writer.open((dir / "r.csv").string(), cols, {}));
  LogRow r;
  r.t_s = std::nan("");
  EXPECT_FALSE(writer.write(r));
  EXPECT_NE(writer.error().find("t is not finite"), std::string::npos) << writer.error();
  r.t_s = 1.0;
  r.has_accel = true;
  r.accel_mps2.y = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(writer.write(r));
  r.accel_mps2.y = 0.0f;
  r.label = "a,b";
  EXPECT_FALSE(writer.write(r));
  r.label = "ok";
  EXPECT_TRUE(writer.write(r));
  ASSERT_TRUE(writer.close());
  LabelledLogReader reader;
  ASSERT_TRUE(reader.open((dir / "r.csv").string()));
  const auto rows = read_all(reader);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].label, "ok");
  EXPECT_EQ(reader.stats().skipped, 0u);
}

TEST(LabelledLogWriter, OpenFailsOnBadPath) {
  LabelledLogWriter writer;
  EXPECT_FALSE(writer.open("/nonexistent/dir/out.csv", LogColumns{}, {}));
  EXPECT_NE(writer.error().find("/nonexistent/dir/out.csv"), std::string::npos);
  EXPECT_FALSE(writer.open("/nonexistent/dir/out.csv.gz", LogColumns{}, {}));
}

// Inputs found by tests/fuzz/reader_fuzz.cpp stay here as regressions.
TEST(LabelledLogReader, FuzzRegressions) {
  const std::string inputs[] = {
      std::string("t\n\x1f", 3),
      std::string("\x1f\x8b", 2),
      "t,t\n",
      "t,p\n1,1e-400\n",
      "t\n9e12\n-9e12\n",
  };
  for (const auto& input : inputs) {
    LabelledLogReader reader;
    reader.set_diagnostic_sink(nullptr);
    if (reader.open_memory(input)) read_all(reader);
    EXPECT_FALSE(reader.summary().empty());
  }
}

TEST(LabelledLogReader, RealRecordingIfPresent) {
  const fs::path dir = fs::path(KINEMA_DATA_DIR) / "broad";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no data at " << dir;
  fs::path file;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().string().size() > 7 && entry.path().string().rfind(".csv.gz") == entry.path().string().size() - 7) {
      file = entry.path();
      break;
    }
  }
  if (file.empty()) GTEST_SKIP() << "no data in " << dir;
  LabelledLogReader reader;
  Capture capture;
  capture.attach(reader);
  ASSERT_TRUE(reader.open(file.string())) << reader.error();
  EXPECT_EQ(reader.meta("format"), "kinema-log 1");
  EXPECT_EQ(reader.meta("dataset"), "broad");
  EXPECT_TRUE(reader.has_gyro() && reader.has_mag() && reader.has_truth());
  LogRow row;
  uint64_t n = 0;
  int64_t last_t_us = std::numeric_limits<int64_t>::min();
  while (reader.next(row)) {
    ASSERT_GT(row.t_us, last_t_us);
    last_t_us = row.t_us;
    ASSERT_TRUE(row.has_accel);
    ASSERT_NEAR(row.true_q.norm(), 1.0f, 1e-2f);
    ++n;
  }
  EXPECT_TRUE(reader.error().empty()) << reader.error();
  EXPECT_GT(n, 1000u);
  EXPECT_EQ(n, reader.stats().rows);
}

}  // namespace
}  // namespace kinema::log

// progress.csv: a run resumed from an older version of the file keeps its rows under today's
// header (new columns are appended, old rows read 0 in them); a file of other columns is refused.
#include "learner/progress_log.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace copo::learner {
namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

size_t fields(const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; }

TEST(ProgressLog, ResumingAnOlderFileKeepsItsRowsUnderTodaysHeader) {
  const std::string dir = testing::TempDir() + "/progress_upgrade";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/progress.csv";
  std::string today;
  { ProgressLog log(path, false); }
  today = lines_of(path).at(0);
  // The columns of the file before the learner-speed issue (28), and one row of them.
  const std::string old_header = today.substr(0, today.find(",ratio_dev_p50"));
  ASSERT_EQ(fields(old_header), 28u);
  std::ostringstream row;
  row << 1;
  for (int k = 1; k < 28; ++k) row << ',' << k;
  const std::string old_row = row.str();
  std::ofstream(path) << old_header << "\n" << old_row << "\n";
  {
    ProgressLog log(path, true);
    IterationStats s;
    s.iteration = 2;
    log.row(s, ProgressExtras{});
  }
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], today);
  EXPECT_EQ(lines[1].rfind(old_row + ",0,", 0), 0u) << lines[1];
  EXPECT_EQ(fields(lines[1]), fields(today));
  EXPECT_EQ(fields(lines[2]), fields(today));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  std::ofstream(path) << "step,reward\n1,2\n";
  EXPECT_THROW(ProgressLog(path, true), std::runtime_error);
  EXPECT_EQ(lines_of(path).at(0), "step,reward");  // nothing lost
}

}  // namespace
}  // namespace copo::learner

// progress.csv: a run resumed from an older version of the file keeps its rows under today's
// header (new columns are appended, old rows read 0 in them); a file of other columns is refused.
// ends_by_source.csv: one row per source and iteration, appended on resume, never overwritten
// when it is some other file.
#include "learner/progress_log.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "learner/ends_log.h"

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

TEST(EndsLog, OneRowPerSourceAppendedOnResumeAndOtherColumnsRefused) {
  const std::string dir = testing::TempDir() + "/ends_log";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/ends_by_source.csv";
  std::filesystem::remove(path);
  IterationStats s;
  s.iteration = 4;
  s.env_steps = 6400;
  s.metrics.ended_by_source[0].add(sim::Termination::kSuccess, 3);
  s.metrics.ended_by_source[0].add(sim::Termination::kOutOfRoad, 2);
  s.metrics.ended_by_source[7].add(sim::Termination::kCrash, 1);
  s.metrics.ended_by_source[7].add(sim::Termination::kMaxStep, 4);
  { EndsLog(path, true).rows(s); }  // resuming a run that had no such file yet: a header
  s.iteration = 5;
  { EndsLog(path, true).rows(s); }
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "iteration,env_steps,source,agents_ended,success,crash,out_of_road,max_step");
  EXPECT_EQ(lines[1], "4,6400,0,5,3,0,2,0");
  EXPECT_EQ(lines[2], "4,6400,7,5,0,1,0,4");
  EXPECT_EQ(lines[4], "5,6400,7,5,0,1,0,4");
  { EndsLog(path, false).rows(s); }  // a new run starts the file again
  EXPECT_EQ(lines_of(path).size(), 3u);

  std::ofstream(path) << "step,reward\n1,2\n";
  try {
    EndsLog log(path, true);
    ADD_FAILURE() << "a file of other columns was appended to";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(lines_of(path).at(0), "step,reward");  // nothing lost
}

}  // namespace
}  // namespace copo::learner

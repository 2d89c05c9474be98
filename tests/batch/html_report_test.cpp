#include "batch/html_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/viz/picture.h"

namespace restock {
namespace {

// RFC 4648, section 10's test vectors.
TEST(HtmlReportTest, Base64MatchesRfc4648) {
  const std::vector<std::pair<std::string, std::string>> vectors = {
      {"", ""}, {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="},
      {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : vectors) EXPECT_EQ(Base64(in), out) << in;
  EXPECT_EQ(Base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(HtmlReportTest, TextIsEscaped) {
  EXPECT_EQ(EscapeHtml("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
}

// A job's stderr and labels reach the page escaped; groups, causes and the crash are all there.
TEST(HtmlReportTest, ThePageHoldsEveryGroupAndFailure) {
  ReportInput in;
  in.command = "restock batch run --verb probe";
  in.jobs_in_batch = 3;
  JobRow ok, crashed;
  ok.job = {"probe", "", 1, {}};
  ok.id = "00000-probe-s1";
  ok.trials = {{"E", "", "", "", true, "", 0.2, "{}"}};
  crashed.job = {"probe", "", 2, {}};
  crashed.id = "00001-probe-s2";
  crashed.status = JobStatus::kCrashed;
  crashed.signal = 11;
  crashed.stderr_tail = "<script>alert(1)</script>";
  crashed.trials = {{"F", "", "", "", false, "crashed", 0.3, "{}"}};
  in.jobs = {ok, crashed};
  const std::string html = HtmlReport(in);
  EXPECT_NE(html.find("probe E"), std::string::npos);
  EXPECT_NE(html.find("probe F"), std::string::npos);
  EXPECT_NE(html.find("signal 11"), std::string::npos);
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);
  EXPECT_NE(html.find("2 of 3 jobs finished"), std::string::npos);
  EXPECT_NE(html.find("50.0%"), std::string::npos);
}

// A run's failed target with a picture of the moment its turn went wrong (failure_<target>.png
// in the job's folder) shows that picture on its card beside the job's workspace picture, with
// what went wrong and a link to that moment of the run's video from result.json; a target without
// one, the workspace picture alone.
TEST(HtmlReportTest, AFailureCardShowsTheMomentItWentWrong) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "restock_report_moment";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "jobs/00000-run-default-s7");
  ASSERT_TRUE(WritePng(Image(40, 30, {200, 30, 30}), (dir / "jobs/00000-run-default-s7/workspace_after.png").string()).ok());
  ASSERT_TRUE(WritePng(Image(40, 30, {30, 30, 200}), (dir / "jobs/00000-run-default-s7/failure_F.png").string()).ok());
  std::ofstream(dir / "jobs/00000-run-default-s7/result.json")
      << R"({"failure_moments": {"F": {"file": "failure_F.png", "sim_t_s": 12.5, "video_t_s": 4.2,
                                      "what": "slipped 14.2 mm / 3.0 deg in the grasp"}}})";
  ReportInput in;
  in.batch_dir = dir.string();
  in.jobs_in_batch = 1;
  JobRow run;
  run.job = {"run", "", 7, {}};
  run.id = "00000-run-default-s7";
  run.out_dir = "jobs/00000-run-default-s7";
  run.thumbnail = "jobs/00000-run-default-s7/workspace_after.png";
  run.trials = {{"E", "", "", "", false, "not_recognized", 1, "{}"}, {"F", "", "", "", false, "slipped", 1, "{}"}};
  in.jobs = {run};
  const std::string html = HtmlReport(in);
  const size_t e = html.find("E: <b>not_recognized"), f = html.find("F: <b>slipped");
  ASSERT_NE(e, std::string::npos);
  ASSERT_NE(f, std::string::npos);
  const std::string e_card = html.substr(e, html.find("</div>", e) - e), f_card = html.substr(f, html.find("</div>", f) - f);
  EXPECT_NE(e_card.find("workspace_after.png\"><img"), std::string::npos) << e_card;
  EXPECT_EQ(e_card.find("failure_"), std::string::npos);
  EXPECT_NE(f_card.find("failure_F.png\"><img"), std::string::npos) << f_card;
  EXPECT_NE(f_card.find("workspace_after.png\"><img"), std::string::npos) << f_card;
  EXPECT_NE(f_card.find("the moment it went wrong: slipped 14.2 mm / 3.0 deg in the grasp"), std::string::npos) << f_card;
  EXPECT_NE(f_card.find("href=\"jobs/00000-run-default-s7/run.mp4#t=4.20\">video at 4.20 s"), std::string::npos) << f_card;
  // A result.json that is no JSON costs the caption, not the card.
  std::ofstream(dir / "jobs/00000-run-default-s7/result.json") << "{not json";
  const std::string bad = HtmlReport(in);
  EXPECT_NE(bad.find("failure_F.png\"><img"), std::string::npos);
  EXPECT_EQ(bad.find("video at"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace restock

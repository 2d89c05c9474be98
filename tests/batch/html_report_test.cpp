#include "batch/html_report.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace restock

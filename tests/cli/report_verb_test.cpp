// `restock report` in a real browser: Debian's headless Chromium renders the page; the test checks
// the screenshot is not blank and shows the charts, the parsed DOM holds the charts and tables,
// and the console stays silent. Skipped, with the reason, where Chromium is not installed.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

#include "tests/cli/run_restock.h"

namespace restock::testing {
namespace {

namespace fs = std::filesystem;

std::string FindChromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(p)) return p;
  return "";
}

// Runs headless Chromium on `page` with `mode` ("--screenshot=F" or "--dump-dom"); returns its
// stdout, its console lines in `console` and its exit code.
int Chromium(const std::string& chromium, const fs::path& page, const std::string& mode, const fs::path& work,
             std::string* out, std::vector<std::string>* console) {
  const fs::path stdout_file = work / "chromium.out", stderr_file = work / "chromium.err";
  const std::string cmd = "timeout 120 " + chromium + " --headless=new --no-sandbox --disable-gpu --disable-dev-shm-usage "
                          "--no-first-run --hide-scrollbars --user-data-dir=" + (work / "profile").string() +
                          " --enable-logging=stderr --v=0 --window-size=1200,1800 " + mode + " file://" +
                          fs::absolute(page).string() + " > " + stdout_file.string() + " 2> " + stderr_file.string();
  const int rc = WEXITSTATUS(std::system(cmd.c_str()));
  *out = Slurp(stdout_file);
  std::istringstream err(Slurp(stderr_file));
  console->clear();
  for (std::string line; std::getline(err, line);)
    if (line.find(":CONSOLE") != std::string::npos) console->push_back(line);
  return rc;
}

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(ReportVerbTest, TheReportIsSelfContainedAndRendersInChromium) {
  const fs::path root = FreshTempDir("restock_report");
  fs::create_directories(root);
  std::ofstream(root / "jobs.yaml") << "jobs:\n"
                                       "  - {verb: probe, seeds: '1:12', options: {success-rate: 0.6, target: E}}\n"
                                       "  - {verb: probe, seeds: '1:12', options: {success-rate: 0.3, target: F}}\n"
                                       "  - {verb: probe, seed: 99, options: {behaviour: segv, target: K}}\n";
  const fs::path batch = root / "b", baseline = root / "baseline.json";
  ASSERT_EQ(RunRestock("batch run --jobs-file " + (root / "jobs.yaml").string() + " --workers 4 --out " +
                           batch.string(), root / "run.log"), 0) << Slurp(root / "run.log");
  ASSERT_EQ(RunRestock("regress --update --baseline " + baseline.string() + " " + batch.string(), root / "u.log"), 0);
  ASSERT_EQ(RunRestock("report " + batch.string() + " --baseline " + baseline.string(), root / "r.log"), 0)
      << Slurp(root / "r.log");
  const fs::path page = batch / "report.html";
  const std::string html = Slurp(page);

  // Self-contained: nothing fetched from anywhere; every picture inlined; links stay beside it.
  EXPECT_EQ(html.find("://"), std::string::npos);
  const std::regex src("src=\"([^\"]*)\"");
  size_t images = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator(); ++it, ++images)
    EXPECT_EQ((*it)[1].str().rfind("data:image/png;base64,", 0), 0u) << (*it)[1].str().substr(0, 60);
  for (const char* id : {"rate-chart", "cause-chart", "time-chart", "rate-table", "cause-table", "regression-table"})
    EXPECT_NE(html.find("id=\"" + std::string(id) + "\""), std::string::npos) << id;
  // One failure card per failed trial: the probes that drew a failure (their picture inlined) and
  // the crashed K, which made no picture.
  const size_t cards = Count(html, "class=\"card\"");
  EXPECT_EQ(images + 1, cards);
  EXPECT_GT(images, 3u);

  const std::string chromium = FindChromium();
  if (chromium.empty())
    GTEST_SKIP() << "Chromium is not installed (Debian's `chromium`, which `scripts/setup.sh test` installs): the "
                    "report was checked as HTML only, not in a browser";
  std::string out;
  std::vector<std::string> console;
  // A page that logs an error must be caught, or a silent console would prove nothing.
  const fs::path noisy = root / "noisy.html";
  std::ofstream(noisy) << "<!doctype html><p>x</p><script>console.error('deliberate')</script>";
  ASSERT_EQ(Chromium(chromium, noisy, "--dump-dom", root, &out, &console), 0);
  ASSERT_EQ(console.size(), 1u) << "the console capture does not work";

  // The DOM as the browser parsed it holds the charts: a bar per group, a box per group.
  ASSERT_EQ(Chromium(chromium, page, "--dump-dom", root, &out, &console), 0) << Slurp(root / "chromium.err");
  EXPECT_EQ(Count(out, "class=\"bar\""), 3u);
  EXPECT_EQ(Count(out, "class=\"box\""), 3u);
  EXPECT_NE(out.find("no evidence"), std::string::npos);  // the baseline is this very batch
  EXPECT_TRUE(console.empty()) << console.front();

  const fs::path shot = root / "report.png";
  ASSERT_EQ(Chromium(chromium, page, "--screenshot=" + shot.string(), root, &out, &console), 0)
      << Slurp(root / "chromium.err");
  EXPECT_TRUE(console.empty()) << console.front();
  int w = 0, h = 0, channels = 0;
  unsigned char* px = stbi_load(shot.c_str(), &w, &h, &channels, 3);
  ASSERT_NE(px, nullptr) << "no screenshot";
  size_t ink = 0, bar = 0;
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i) {
    const int r = px[3 * i], g = px[3 * i + 1], b = px[3 * i + 2];
    ink += r + g + b < 600;  // not white
    bar += std::abs(r - 0x4C) < 12 && std::abs(g - 0x78) < 12 && std::abs(b - 0xA8) < 12;  // the bars' blue
  }
  stbi_image_free(px);
  EXPECT_EQ(w, 1200);
  EXPECT_GT(ink, static_cast<size_t>(w) * h / 50) << "the screenshot is (nearly) blank";
  EXPECT_GT(bar, 3000u) << "no success-rate bars in the screenshot";
}

}  // namespace
}  // namespace restock::testing

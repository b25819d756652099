// The demo's report as a reader sees it: headless Chromium (Debian's `chromium`,
// installed by `make deps`) opens index.html from disk with the network
// unused, takes a screenshot, and dumps the DOM after load; the report's
// inline script has marked every figure with whether it decoded, its size
// and its share of coloured (data) pixels. A missing chromium fails the test.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>


#include "support/cli.hpp"

using namespace resotherm::test;
namespace fs = std::filesystem;

namespace {

bool chromium_installed() { return std::system("command -v chromium >/dev/null 2>&1") == 0; }

struct BrowserRun {
  int status = -1;
  std::string dom;
};

// One chromium run both screenshots and dumps the DOM (start-up dominates).
BrowserRun open_in_chromium(const fs::path& html, const fs::path& png, const fs::path& work) {
  const fs::path profile = work / "chromium-profile";
  fs::remove_all(profile);
  const fs::path dom = work / "dom.html";
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
      "--disable-component-update --disable-sync --disable-extensions --hide-scrollbars --user-data-dir='" +
      profile.string() + "' --screenshot='" + png.string() + "' --window-size=1280,2400 --dump-dom 'file://" +
      fs::absolute(html).string() + "' >'" + dom.string() + "' 2>'" + (work / "chromium.err").string() + "'";
  BrowserRun r;
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.dom = read_file(dom);
  fs::remove_all(profile);
  return r;
}

// Headless Chromium will not make its window narrower than 500 px, so the
// page is laid out in iframes of the widths under test (media queries and
// the viewport follow the iframe's width), inside a harness page that
// copies each frame's layout width into its own DOM.
BrowserRun open_at_widths(const fs::path& html, const std::vector<int>& widths, const fs::path& png,
                          const fs::path& work) {
  std::string frames, total;
  int window = 20;
  for (int w : widths) {
    frames += "<iframe data-width=\"" + std::to_string(w) + "\" src=\"file://" + fs::absolute(html).string() +
              "\" style=\"width:" + std::to_string(w) + "px;height:900px;border:0;margin-right:10px\"></iframe>";
    window += w + 14;
  }
  write_file(work / "harness.html",
             "<!DOCTYPE html><html><body style=\"margin:0;white-space:nowrap\">" + frames +
                 "<script>document.querySelectorAll('iframe').forEach(function (f) {"
                 "f.addEventListener('load', function () {"
                 "var d = f.contentDocument, b = d.body.dataset;"
                 "f.dataset.scrollWidth = d.documentElement.scrollWidth;"
                 "f.dataset.innerWidth = f.contentWindow.innerWidth;"
                 "f.dataset.figuresLoaded = b.figuresLoaded + '/' + b.figures; }); });</script></body></html>");
  const fs::path profile = work / "chromium-profile";
  fs::remove_all(profile);
  const fs::path dom = work / "harness-dom.html";
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
      "--disable-component-update --disable-sync --disable-extensions --hide-scrollbars --allow-file-access-from-files "
      "--user-data-dir='" + profile.string() + "' --screenshot='" + png.string() + "' --window-size=" +
      std::to_string(window) + ",900 --dump-dom 'file://" + fs::absolute(work / "harness.html").string() + "' >'" +
      dom.string() + "' 2>'" + (work / "chromium.err").string() + "'";
  BrowserRun r;
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.dom = read_file(dom);
  fs::remove_all(profile);
  return r;
}

// The value of attribute `name` in the tag starting at `tag` (std::regex
// overflows its stack on tags that hold a whole SVG as base64).
std::string attribute(const std::string& html, std::size_t tag, const std::string& name) {
  const std::size_t end = html.find('>', tag);
  const std::size_t at = html.find(" " + name + "=\"", tag);
  if (at == std::string::npos || at > end) return "";
  const std::size_t begin = at + name.size() + 3;
  return html.substr(begin, html.find('"', begin) - begin);
}

}  // namespace

TEST(ReportInBrowser, EveryFigureLoadsWithDataAndTheScreenshotIsTaken) {
  ASSERT_TRUE(chromium_installed()) << "chromium is not installed: run `make deps` (Debian package chromium)";
  // The demo: the paper's experiment on the simulator, chamber calibration,
  // then the 6 h static test compensated; it writes DIR/index.html.
  const auto dir = scratch_dir();
  const auto out = dir / "demo";
  const auto r = run_resotherm("demo --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;

  const fs::path png = dir / "report-screenshot.png";
  const auto browser = open_in_chromium(out / "index.html", png, dir);
  ASSERT_EQ(browser.status, 0) << read_file(dir / "chromium.err");

  // The load handler ran and counted the figures.
  const std::size_t body = browser.dom.find("<body");
  ASSERT_NE(body, std::string::npos);
  EXPECT_EQ(attribute(browser.dom, body, "data-figures"), "5") << "no figure marks in the DOM dump";
  EXPECT_EQ(attribute(browser.dom, body, "data-figures-loaded"), "5");
  // Each figure: decoded at gnuplot's size, and with coloured data in it.
  // An empty gnuplot frame (axes, grid, labels) has no coloured pixels; the
  // sparsest of our figures has ~0.5 % of them at this size.
  std::size_t figures = 0;
  for (auto at = browser.dom.find("<img class=\"figure\""); at != std::string::npos;
       at = browser.dom.find("<img class=\"figure\"", at + 1)) {
    ++figures;
    const std::string alt = attribute(browser.dom, at, "alt").substr(0, 60);
    EXPECT_EQ(attribute(browser.dom, at, "data-loaded"), "yes") << alt;
    EXPECT_EQ(attribute(browser.dom, at, "data-natural-width"), "800") << alt;
    const std::string height = attribute(browser.dom, at, "data-natural-height");
    EXPECT_GE(height.empty() ? 0 : std::stoi(height), 450) << alt;
    const std::string colour = attribute(browser.dom, at, "data-colour-fraction");
    ASSERT_FALSE(colour.empty() || colour == "unknown") << "canvas read failed: " << alt;
    EXPECT_GT(std::stod(colour), 0.002) << "figure without data: " << alt;
  }
  EXPECT_EQ(figures, 5u);

  // A PNG, of the page size, and not blank (a blank 1280×2400 page is a few kB).
  const std::string shot = read_file(png);
  ASSERT_GE(shot.size(), 24u);
  EXPECT_EQ(shot.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(shot[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(shot[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(shot[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(shot[at + 3]));
  };
  EXPECT_EQ(be32(16), 1280u);  // IHDR width
  EXPECT_EQ(be32(20), 2400u);  // IHDR height
  EXPECT_GT(shot.size(), 100'000u);
}

TEST(ReportInBrowser, ThePageIsNoWiderThanTheWindowAt400And1280Px) {
  ASSERT_TRUE(chromium_installed()) << "chromium is not installed: run `make deps` (Debian package chromium)";
  const auto dir = scratch_dir();
  const auto out = dir / "demo";
  const auto r = run_resotherm("demo --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  // Kept as the test's artefact: the page at 400 px beside the page at 1280 px.
  const auto browser = open_at_widths(out / "index.html", {400, 1280}, dir / "report-400-1280.png", dir);
  ASSERT_EQ(browser.status, 0) << read_file(dir / "chromium.err");
  std::size_t frames = 0;
  for (auto at = browser.dom.find("<iframe"); at != std::string::npos; at = browser.dom.find("<iframe", at + 1)) {
    ++frames;
    const std::string width = attribute(browser.dom, at, "data-width");
    const std::string inner = attribute(browser.dom, at, "data-inner-width");
    const std::string scroll = attribute(browser.dom, at, "data-scroll-width");
    ASSERT_FALSE(scroll.empty()) << "frame " << width << " px: the page did not load";
    EXPECT_EQ(inner, width) << "the frame is not the width under test";
    EXPECT_LE(std::stoi(scroll), std::stoi(width)) << "at " << width << " px the page is " << scroll << " px wide";
    EXPECT_EQ(attribute(browser.dom, at, "data-figures-loaded"), "5/5") << width << " px";
    std::printf("[ width    ] window %s px: page %s px\n", width.c_str(), scroll.c_str());
  }
  EXPECT_EQ(frames, 2u);
}

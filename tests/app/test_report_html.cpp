// report.html (docs/report.md "The HTML page"): the page HtmlDocument writes (escaping, the same
// bytes twice, no reference to the network or another file, the rows dygraphs gets, decimation
// that keeps a curve's envelope), and what a reader sees in a real browser: headless Chromium
// driven by chromedriver over WebDriver (plain HTTP/JSON on loopback) opens the page, and the
// test reads the tables' cells, finds every chart drawn into its canvas, hovers an Allan chart
// and reads the readout, zooms by dragging and back by double-clicking, and reads the console.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <inswb/app/exit_codes.hpp>
#include <regex>
#include <thread>

#include "cli_runner.hpp"
#include "shared_data.hpp"

// The page's classes themselves when test_app compiles them (app/report/src on its include path).
#if __has_include("html.hpp")
#include "html.hpp"
#include "html_chart.hpp"
#define INSWB_TEST_HTML_DOCUMENT 1
#endif

namespace inswb::app {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr const char* kChromedriver = "/usr/bin/chromedriver";

// ---- a minimal WebDriver client ----------------------------------------------------------------

struct Reply {
  int status = -1;
  json body;
};

bool send_all(int fd, const std::string& s) {
  for (std::size_t done = 0; done < s.size();) {
    const ssize_t n = ::send(fd, s.data() + done, s.size() - done, MSG_NOSIGNAL);
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// One HTTP/1.1 request to 127.0.0.1:port; the reply's body read to its Content-Length.
Reply http(int port, const std::string& method, const std::string& path, const json& body = nullptr) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  Reply r;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return r;
  }
  timeval tv{60, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const std::string payload = body.is_null() ? std::string() : body.dump();
  const std::string request = method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                              "\r\nConnection: close\r\nContent-Type: application/json; charset=utf-8\r\n"
                              "Content-Length: " +
                              std::to_string(payload.size()) + "\r\n\r\n" + payload;
  std::string in;
  if (send_all(fd, request)) {
    char buf[65536];
    std::size_t need = std::string::npos;
    for (;;) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      in.append(buf, static_cast<std::size_t>(n));
      const std::size_t head = in.find("\r\n\r\n");
      if (head != std::string::npos && need == std::string::npos) {
        std::smatch m;
        const std::string headers = in.substr(0, head);
        if (std::regex_search(headers, m, std::regex("content-length: *([0-9]+)", std::regex::icase)))
          need = head + 4 + std::stoul(m[1]);
      }
      if (need != std::string::npos && in.size() >= need) break;
    }
  }
  ::close(fd);
  const std::size_t head = in.find("\r\n\r\n");
  if (in.rfind("HTTP/1.1 ", 0) != 0 || head == std::string::npos) return r;
  r.status = std::stoi(in.substr(9, 3));
  r.body = json::parse(in.substr(head + 4), nullptr, false);
  return r;
}

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

// chromedriver in a process group of its own (with the Chromium it starts), ended with the
// object: the session closed, then the group terminated, whatever the test did.
class Browser {
 public:
  explicit Browser(const fs::path& dir) : dir_(dir), port_(free_port()) {
    fs::create_directories(dir_ / "home");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      const int log = ::open((dir_ / "chromedriver.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(log, 1), ::dup2(log, 2);
      ::setenv("HOME", (dir_ / "home").c_str(), 1);
      const std::string port = "--port=" + std::to_string(port_);
      ::execl(kChromedriver, "chromedriver", port.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);  // also from here: no race with the child's own call
    for (int i = 0; i < 300 && !ready(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const json caps = {{"browserName", "chrome"},
                       {"goog:chromeOptions",
                        {{"binary", kChromium},
                         {"args",
                          {"--headless=new", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files",
                           "--window-size=1200,1000", "--user-data-dir=" + (dir_ / "profile").string()}}}},
                       {"goog:loggingPrefs", {{"browser", "ALL"}}}};
    const Reply r = http(port_, "POST", "/session", {{"capabilities", {{"alwaysMatch", caps}}}});
    if (r.status == 200) session_ = r.body["value"].value("sessionId", "");
    if (session_.empty())
      error_ = "no WebDriver session: " + r.body.dump() + " (" + (dir_ / "chromedriver.log").string() + ")";
  }
  ~Browser() {
    if (!session_.empty()) http(port_, "DELETE", "/session/" + session_);
    if (pid_ > 0) {
      ::kill(-pid_, SIGTERM);
      for (int i = 0; i < 40 && ::waitpid(pid_, nullptr, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, WNOHANG);
    }
  }
  Browser(const Browser&) = delete;
  Browser& operator=(const Browser&) = delete;

  const std::string& error() const { return error_; }
  json command(const std::string& method, const std::string& what, const json& body = json::object()) {
    const Reply r = http(port_, method, "/session/" + session_ + what, method == "GET" ? json() : body);
    EXPECT_EQ(r.status, 200) << method << " " << what << ": " << r.body.dump();
    return r.body.is_object() ? r.body.value("value", json()) : json();
  }
  void open(const fs::path& page) { command("POST", "/url", {{"url", "file://" + fs::absolute(page).string()}}); }
  json run(const std::string& script) {
    return command("POST", "/execute/sync", {{"script", script}, {"args", json::array()}});
  }
  /// Mouse actions with the pointer at offsets from the centre of the element `css` selects.
  void mouse(const std::string& css, const std::vector<json>& moves) {
    run("document.querySelector('" + css + "').scrollIntoView({block: 'center'}); return 0;");
    const json el = command("POST", "/element", {{"using", "css selector"}, {"value", css}});
    json actions = json::array();
    for (const auto& m : moves) {
      json a = m;
      if (a["type"] == "pointerMove") a["origin"] = el;
      actions.push_back(a);
    }
    command(
        "POST", "/actions",
        {{"actions",
          {{{"type", "pointer"}, {"id", "mouse"}, {"parameters", {{"pointerType", "mouse"}}}, {"actions", actions}}}}});
  }
  json browser_log() { return command("POST", "/se/log", {{"type", "browser"}}); }

 private:
  bool ready() { return http(port_, "GET", "/status").body.is_object(); }
  fs::path dir_;
  int port_;
  pid_t pid_ = -1;
  std::string session_, error_;
};

json move_to(int x, int y) { return {{"type", "pointerMove"}, {"duration", 0}, {"x", x}, {"y", y}}; }

// What every page must show: no error in the page or its console, every chart drawn.
void expect_clean_and_drawn(Browser& b, std::size_t charts) {
  EXPECT_EQ(b.run("return document.documentElement.getAttribute('data-errors');"), "0");
  const json drawn = b.run(
      "return Array.from(document.querySelectorAll('div.chart')).map(d => "
      "[d.id, d.getAttribute('data-drawn') === 'true' && d.querySelectorAll('canvas').length > 0 && "
      "d.querySelector('canvas').width > 100]);");
  EXPECT_EQ(drawn.size(), charts);
  for (const auto& d : drawn) EXPECT_TRUE(d[1].get<bool>()) << d[0] << " not drawn";
  for (const auto& entry : b.browser_log()) EXPECT_NE(entry.value("level", ""), "SEVERE") << entry.dump();
}

bool have_chromium() { return fs::exists(kChromium) && fs::exists(kChromedriver); }

#ifdef INSWB_TEST_HTML_DOCUMENT
// ---- the page HtmlDocument writes ----------------------------------------------------------------

using report::detail::ChartSpec;
using report::detail::Figure;
using report::detail::HtmlDocument;
using report::detail::Series;

Figure figure_of(std::vector<ChartSpec> charts, int columns, const std::string& caption) {
  Figure f;
  f.charts = std::move(charts);
  f.columns = columns;
  f.caption = caption;
  return f;
}

json button(bool down) { return {{"type", down ? "pointerDown" : "pointerUp"}, {"button", 0}}; }

const std::array<unsigned char, 3> kBlue{31, 119, 180}, kRed{214, 39, 40}, kInk{30, 30, 30};

// An Allan chart as figures.cpp draws one: per axis σ(τ), its two dashed 68 % bounds, the fit.
ChartSpec allan_chart() {
  ChartSpec c;
  c.title = "Allan deviation, gyroscopes";
  c.x_label = "averaging time τ [s]";
  c.y_label = "Allan deviation σ(τ) [°/h]";
  c.log_x = c.log_y = true;
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<double> tau, s, lo, hi;
    for (int i = 0; i < 40; ++i) {
      tau.push_back(0.01 * std::pow(10.0, i / 8.0));
      s.push_back((1.0 + axis) / std::sqrt(tau.back()) + 0.01 * std::sqrt(tau.back()));
      lo.push_back(s.back() * 0.9), hi.push_back(s.back() * 1.1);
    }
    const std::string name = axis ? "gyro_y" : "gyro_x";
    const auto color = axis ? kRed : kBlue;
    c.series.push_back({name, tau, s, color, 2.2});
    c.series.push_back({axis ? "" : "68 % bounds", tau, lo, color, 0.8, true});
    c.series.push_back({"", tau, hi, color, 0.8, true});
    c.series.push_back({axis ? "" : "IEEE 952 fit", tau, s, kInk, 1.0, true});
  }
  return c;
}

// A grid panel as thermal_figures.cpp draws one: a band, the fit, error bars with caps (segments),
// plateaus as markers, a held-out diamond.
ChartSpec thermal_panel(int k) {
  ChartSpec c;
  c.title = "bias_" + std::string(1, "xyz"[k % 3]);
  c.x_label = "T [°C]";
  c.y_label = "µg";
  std::vector<double> T, lo, mid, hi;
  for (int i = 0; i <= 20; ++i) T.push_back(-10.0 + 3.0 * i), mid.push_back(0.5 * T.back() + k);
  for (double m : mid) lo.push_back(m - 1.0), hi.push_back(m + 1.0);
  Series band{k ? "" : "±1σ of the fit", T, lo, kBlue};
  band.y_upper = hi;
  c.series.push_back(band);
  c.series.push_back({k ? "" : "fit", T, mid, kBlue, 2.2});
  Series bars{"", {}, {}, kInk, 1.3};
  bars.segments = true;
  for (double x : {0.0, 20.0, 40.0})
    bars.x.insert(bars.x.end(), {x, x, x - 1, x + 1, x - 1, x + 1}),
        bars.y.insert(bars.y.end(), {0.5 * x + k - 1, 0.5 * x + k + 1, 0.5 * x + k - 1, 0.5 * x + k - 1,
                                     0.5 * x + k + 1, 0.5 * x + k + 1});
  c.series.push_back(bars);
  c.series.push_back(
      {k ? "" : "plateau ±1σ", {0.0, 20.0, 40.0}, {k + 0.0, 10.0 + k, 20.0 + k}, kInk, 1.0, false, true});
  Series held{k ? "" : "held out", {30.0}, {15.0 + k}, kRed, 1.0, false, true};
  held.marker = Series::Marker::kDiamond;
  c.series.push_back(held);
  return c;
}

// A preprocessing channel: 360 000 samples, a spike each way that the page must keep.
ChartSpec long_chart() {
  ChartSpec c;
  c.title = "gx: raw and low-passed";
  c.x_label = "time [s]";
  c.y_label = "gx [°/s]";
  std::vector<double> t, raw, low;
  for (int i = 0; i < 360000; ++i)
    t.push_back(0.01 * i), low.push_back(std::sin(1e-4 * i)), raw.push_back(low.back() + 0.1 * std::sin(1.7 * i));
  raw[123457] = 7.25, raw[234567] = -6.5;
  c.series.push_back({"raw", t, raw, {170, 170, 170}, 1.0});
  c.series.push_back({"sinc low-pass", t, low, kRed, 2.0});
  return c;
}

// 1 × 1 px, grey: the PNG of a figure without chart specs.
const unsigned char kPng[] = {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
                              0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x00, 0x00, 0x00,
                              0x00, 0x3a, 0x7e, 0x9b, 0x55, 0x00, 0x00, 0x00, 0x0a, 0x49, 0x44, 0x41, 0x54, 0x78,
                              0x9c, 0x63, 0x68, 0x00, 0x00, 0x00, 0x82, 0x00, 0x81, 0x4c, 0x17, 0xd7, 0xdf, 0x00,
                              0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};

std::string page(const fs::path& dir) {
  HtmlDocument d("Report of <unit> & \"friends\"");
  d.title("INS characterization report");
  d.heading("Verdict <first>");
  d.table({"stage", "verdict"},
          {{"allan", "PASS"}, {"calibrate", "MARGINAL"}, {"align", "FAIL (95 %)"}, {"x", "PASSED"}}, {});
  d.paragraph("Tags <b>are</b> text & so are 'quotes' \"here\"; </script> too.");
  d.heading("Figures");
  d.figure(figure_of({allan_chart()}, 1, "Allan deviation with 68 % bounds."));
  d.figure(figure_of({thermal_panel(0), thermal_panel(1), thermal_panel(2), thermal_panel(3)}, 3, "A grid."));
  d.figure(figure_of({long_chart()}, 1, "A long channel."));
  testsupport::write_text(dir / "one.png", std::string(reinterpret_cast<const char*>(kPng), sizeof kPng));
  Figure png = figure_of({}, 1, "A PNG only.");
  png.png = dir / "one.png";
  d.figure(png);
  return d.str();
}

TEST(ReportHtml, TextIsEscapedAndVerdictWordsAreMarked) {
  const fs::path dir = testsupport::temp_dir("html_escape");
  const std::string p = page(dir);
  EXPECT_THAT(p, HasSubstr("<title>Report of &lt;unit&gt; &amp; &quot;friends&quot;</title>"));
  EXPECT_THAT(p, HasSubstr("<h2 id=\"sec-1\">Verdict &lt;first&gt;</h2>"));
  EXPECT_THAT(p, HasSubstr("<a href=\"#sec-2\">Figures</a>"));
  EXPECT_THAT(p, HasSubstr("Tags &lt;b&gt;are&lt;/b&gt; text &amp; so are &#39;quotes&#39; &quot;here&quot;; "
                           "&lt;/script&gt; too."));
  EXPECT_THAT(p, HasSubstr("<td><span class=\"verdict pass\">PASS</span></td>"));
  EXPECT_THAT(p, HasSubstr("<td><span class=\"verdict marginal\">MARGINAL</span></td>"));
  EXPECT_THAT(p, HasSubstr("<td><span class=\"verdict fail\">FAIL</span> (95 %)</td>"));
  EXPECT_THAT(p, HasSubstr("<td>PASSED</td>"));  // a word, not a verdict
  // Text inside a script cannot end it: one </script> per <script>.
  EXPECT_EQ(testsupport::count(p, "<script"), testsupport::count(p, "</script>"));
  EXPECT_THAT(p, HasSubstr("\"title\":\"Allan deviation, gyroscopes\""));
  fs::remove_all(dir);
}

TEST(ReportHtml, SameBytesTwiceAndNoOtherFile) {
  const fs::path dir = testsupport::temp_dir("html_determinism");
  const std::string a = page(dir), b = page(dir);
  EXPECT_EQ(a, b);
  // No file and no network: sources and links are inline or in-page; the one "://" is the
  // library's license line.
  for (const char* attr : {"src=\"", "href=\""}) {
    const std::regex ref(std::string(attr) + "([^\"]{0,22})");
    for (auto it = std::sregex_iterator(a.begin(), a.end(), ref); it != std::sregex_iterator(); ++it) {
      const std::string to = (*it)[1];
      EXPECT_TRUE(to.rfind("data:image/png;base64,", 0) == 0 || to.rfind("#", 0) == 0) << attr << to;
    }
  }
  for (const char* no : {"@import", "url(", "sourceMappingURL", "<link", "<iframe"}) EXPECT_THAT(a, Not(HasSubstr(no)));
  for (std::size_t at = a.find("://"); at != std::string::npos; at = a.find("://", at + 1)) {
    const std::size_t line = a.rfind('\n', at);
    EXPECT_THAT(a.substr(line + 1, at - line), HasSubstr("@license")) << a.substr(at - 40, 80);
  }
  HtmlDocument d("t");
  d.paragraph("x");
  d.write(dir / "p.html");
  EXPECT_EQ(testsupport::slurp(dir / "p.html"), d.str());
  EXPECT_FALSE(fs::exists(dir / "p.html.inswb-tmp"));
  try {
    d.write(dir / "missing" / "p.html");
    ADD_FAILURE() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing/p.html"));
  }
  fs::remove_all(dir);
}

// The rows dygraphs gets, by hand: the union of the series' x, null where a series has no point;
// a series whose x runs backwards split over columns; two pieces of one column cut by a NaN row.
TEST(ReportHtml, RowsAreTheUnionOfTheSeriesX) {
  ChartSpec c;
  c.series.push_back({"a", {1, 2, 3}, {10, 20, 30}, kBlue});
  c.series.push_back({"b", {2, 4}, {-1, -2}, kRed});
  EXPECT_THAT(report::detail::chart_html(c, "c").html, HasSubstr(",[[1,10,null],[2,20,-1],[3,30,null],[4,null,-2]],"));
  ChartSpec bars;  // a segment across and one up through its middle: two columns
  bars.series.push_back({"", {0, 1, 0.5, 0.5}, {0, 1, 0, 2}, kInk});
  bars.series.back().segments = true;
  EXPECT_THAT(report::detail::chart_html(bars, "c").html,
              HasSubstr(",[[0,0,null],[0.5,null,0],[0.5,null,2],[1,1,null]],"));
  ChartSpec apart;  // two segments side by side: one column, a gap between them
  apart.series.push_back({"", {0, 1, 2, 3}, {0, 1, 0, 1}, kInk});
  apart.series.back().segments = true;
  EXPECT_THAT(report::detail::chart_html(apart, "c").html, HasSubstr(",[[0,0],[1,1],[1.5,NaN],[2,0],[3,1]],"));
  ChartSpec log;  // log axes drop what they cannot draw, as the PNG does
  log.log_x = log.log_y = true;
  log.series.push_back({"a", {0, 1, 10, 100}, {1, -1, 2, 3}, kBlue});
  EXPECT_THAT(report::detail::chart_html(log, "c").html, HasSubstr(",[[10,2],[100,3]],"));
}

TEST(ReportHtml, DecimationKeepsTheEnvelope) {
  const std::size_t n = 100000;
  std::vector<double> y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = std::sin(0.001 * i), z[i] = std::cos(0.002 * i);
  y[12345] = 9.0, y[67890] = -9.0, z[500] = NAN;
  const auto idx = report::detail::envelope_indices(n, {y, z});
  EXPECT_LE(idx.size(), report::detail::kPageMaxPoints);
  EXPECT_GT(idx.size(), report::detail::kPageMaxPoints / 2);
  EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  for (std::size_t must : {std::size_t{0}, n - 1, std::size_t{12345}, std::size_t{67890}})
    EXPECT_TRUE(std::binary_search(idx.begin(), idx.end(), must)) << must;
  // Every stretch's extremes of both series, as a min/max pass over the buckets finds them.
  const std::size_t buckets = (report::detail::kPageMaxPoints - 2) / 4;
  for (std::size_t b = 0; b < buckets; ++b) {
    const auto lo = z.begin() + static_cast<long>(b * n / buckets),
               hi = z.begin() + static_cast<long>((b + 1) * n / buckets);
    const auto is_nan = [](double v) { return std::isnan(v); };
    if (std::any_of(lo, hi, is_nan)) continue;
    EXPECT_TRUE(
        std::binary_search(idx.begin(), idx.end(), static_cast<std::size_t>(std::max_element(lo, hi) - z.begin())));
    EXPECT_TRUE(
        std::binary_search(idx.begin(), idx.end(), static_cast<std::size_t>(std::min_element(lo, hi) - z.begin())));
  }
  // On the page: the long channel drawn from at most 4000 rows, both spikes in them, said so.
  const auto chart = report::detail::chart_html(long_chart(), "c");
  EXPECT_TRUE(chart.decimated);
  const std::size_t at = chart.html.find(",[[");
  const std::string rows = chart.html.substr(at, chart.html.find("]],", at) - at);
  EXPECT_LE(testsupport::count(rows, "],["), report::detail::kPageMaxPoints);
  EXPECT_THAT(rows, HasSubstr(",7.25,"));
  EXPECT_THAT(rows, HasSubstr(",-6.5,"));
  const fs::path dir = testsupport::temp_dir("html_decimation");
  EXPECT_THAT(page(dir), HasSubstr("the minimum and maximum of each stretch"));
  fs::remove_all(dir);
}

TEST(ReportHtmlBrowser, ChartsDrawHoverZoomAndReset) {
  if (!have_chromium()) GTEST_SKIP() << kChromium << " or " << kChromedriver << " is absent (scripts/setup.sh)";
  const fs::path dir = testsupport::temp_dir("html_browser");
  const std::string p = page(dir);
  testsupport::write_text(dir / "page.html", p);
  Browser b(dir / "browser");
  ASSERT_EQ(b.error(), "");
  b.open(dir / "page.html");
  expect_clean_and_drawn(b, 6);  // the Allan chart, four panels, the long channel
  EXPECT_EQ(b.run("return Array.from(document.querySelectorAll('table.report-table td')).map(t => t.innerText);"),
            json({"allan", "PASS", "calibrate", "MARGINAL", "align", "FAIL (95 %)", "x", "PASSED"}));
  EXPECT_EQ(b.run("return getComputedStyle(document.querySelector('.verdict.fail')).color;"), "rgb(155, 17, 17)");
  EXPECT_EQ(b.run("return document.querySelector('figure.png img').naturalWidth;"), 1);
  // Before any hover the legend lists the named curves; hovering reads x and every curve.
  EXPECT_EQ(b.run("return Array.from(document.querySelectorAll('#chart-1-readout .entry')).map(e => e.innerText);"),
            json({"gyro_x", "68 % bounds", "IEEE 952 fit", "gyro_y"}));
  b.mouse("#chart-1", {move_to(0, 0)});
  const std::string readout = b.run("return document.getElementById('chart-1-readout').innerText;");
  EXPECT_TRUE(std::regex_search(readout, std::regex("averaging time τ \\[s\\] = [0-9.]+"))) << readout;
  for (const char* axis : {"gyro_x", "gyro_y"})
    EXPECT_TRUE(std::regex_search(readout, std::regex(std::string(axis) + ": [0-9.]+ \\[[0-9.]+, [0-9.]+\\]")))
        << readout;
  EXPECT_THAT(readout, HasSubstr("IEEE 952 fit: "));
  EXPECT_THAT(readout, HasSubstr("IEEE 952 fit (gyro_y): "));  // the second axis's fit
  // The readout's numbers are the row's: σ within its bounds.
  const std::smatch m = [&] {
    std::smatch s;
    std::regex_search(readout, s, std::regex("gyro_x: ([0-9.e+-]+) \\[([0-9.e+-]+), ([0-9.e+-]+)\\]"));
    return s;
  }();
  ASSERT_EQ(m.size(), 4u);
  EXPECT_LT(std::stod(m[2]), std::stod(m[1]));
  EXPECT_LT(std::stod(m[1]), std::stod(m[3]));
  // A grid panel without names reads the first panel's.
  b.mouse("#chart-3", {move_to(0, 0)});
  EXPECT_THAT(b.run("return document.getElementById('chart-3-readout').innerText;").get<std::string>(),
              HasSubstr("fit: "));
  // Drag across the long channel: it zooms in; a double-click zooms out again.
  const std::string range = "return document.getElementById('chart-6').inswbChart.xAxisRange();";
  const json full = b.run(range);
  b.mouse("#chart-6", {move_to(-200, 0), button(true), move_to(100, 0), button(false)});
  const json zoomed = b.run(range);
  EXPECT_GT(zoomed[0].get<double>(), full[0].get<double>() + 100.0);
  EXPECT_LT(zoomed[1].get<double>(), full[1].get<double>() - 100.0);
  b.mouse("#chart-6", {move_to(0, 0), button(true), button(false), button(true), button(false)});
  EXPECT_EQ(b.run(range), full);
  expect_clean_and_drawn(b, 6);
  fs::remove_all(dir);
}

#else
TEST(ReportHtml, PageUnitTestsNeedTheReportSources) {
  GTEST_SKIP() << "test_app does not compile app/report/src/html.cpp and html_chart.cpp (tests/CMakeLists.txt)";
}
#endif

// ---- the report's page, from the command line --------------------------------------------------

TEST(ReportHtmlBrowser, DemoReportReadsInChromium) {
  if (!have_chromium()) GTEST_SKIP() << kChromium << " or " << kChromedriver << " is absent (scripts/setup.sh)";
  ::unsetenv("DISPLAY");
  const fs::path dir = testsupport::temp_dir("report_html");
  const CliRun demo = inswb({"demo", "-o", dir.string(), "--no-db"});
  ASSERT_EQ(demo.code, kExitOk) << demo.err;
  ASSERT_TRUE(fs::exists(dir / "report.html")) << demo.out;
  const std::string page = testsupport::slurp(dir / "report.html");
  const std::size_t pngs = static_cast<std::size_t>(std::distance(fs::directory_iterator(dir / "figures"), {}));
  {
    Browser b(dir / "browser");
    ASSERT_EQ(b.error(), "");
    b.open(dir / "report.html");
    // The tables as a reader sees them: each cell's rendered text is the page's text of it.
    const json cells =
        b.run("return Array.from(document.querySelectorAll('table.report-table td')).map(td => td.innerText.trim());");
    std::vector<std::string> source;
    const std::regex td("<td>([\\s\\S]*?)</td>"), tag("<[^>]*>");
    for (auto it = std::sregex_iterator(page.begin(), page.end(), td); it != std::sregex_iterator(); ++it) {
      std::string text = std::regex_replace((*it)[1].str(), tag, "");
      for (const auto& [entity, ch] : {std::pair<std::string, std::string>{"&lt;", "<"},
                                       {"&gt;", ">"},
                                       {"&quot;", "\""},
                                       {"&#39;", "'"},
                                       {"&amp;", "&"}})
        for (std::size_t at = text.find(entity); at != std::string::npos; at = text.find(entity, at + 1))
          text.replace(at, entity.size(), ch);
      source.push_back(text);
    }
    ASSERT_GT(cells.size(), 40u);
    ASSERT_EQ(cells.size(), source.size());
    for (std::size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(cells[i].get<std::string>(), source[i]) << "cell " << i;
    EXPECT_THAT(cells.dump(), HasSubstr("DEMO-001"));
    // Every figure of the PDF is on the page: each chart of it drawn, or its PNG inline.
    const json figs = b.run(
        "return Array.from(document.querySelectorAll('figure')).map(f => f.querySelectorAll('div.chart').length + "
        "Array.from(f.querySelectorAll('img')).filter(i => i.complete && i.naturalWidth > 0).length);");
    EXPECT_EQ(figs.size(), pngs);
    for (const auto& n : figs) EXPECT_GE(n.get<int>(), 1);
    expect_clean_and_drawn(b, testsupport::count(page, "<div class=\"chart\" id="));
    // The gyros' Allan chart: hovering reads τ and each axis's σ(τ) with its 68 % bounds.
    const std::string allan = b.run(
        "for (const d of document.querySelectorAll('div.chart')) "
        "  if (d.getAttribute('aria-label').startsWith('Allan deviation, gyro')) return d.id; return '';");
    ASSERT_NE(allan, "");
    b.mouse("#" + allan, {move_to(-100, 0)});
    const std::string readout = b.run("return document.getElementById('" + allan + "-readout').innerText;");
    EXPECT_THAT(readout, HasSubstr("averaging time τ [s] = "));
    for (const char* axis : {"gyro_x: ", "gyro_y: ", "gyro_z: "}) EXPECT_THAT(readout, HasSubstr(axis));
    EXPECT_TRUE(std::regex_search(readout, std::regex("gyro_x: [0-9.e+-]+ \\[[0-9.e+-]+, [0-9.e+-]+\\]"))) << readout;
  }
  // The same results, the same bytes: the report again with the demo's unit (its session names it).
  const CliRun again = inswb({"report", dir.string(), "--device", "IMU500 (simulated)", "--serial", "DEMO-001"});
  ASSERT_EQ(again.code, kExitOk) << again.err;
  EXPECT_TRUE(testsupport::slurp(dir / "report.html") == page) << "report.html differs from the demo's";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace inswb::app

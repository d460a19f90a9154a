// report.html of an eval (eval/report_page.h): report.md's Markdown as HTML, the trial rows and
// their replay links, everything escaped.

#include "pushgrasp/eval/report_page.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace pushgrasp::eval {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(ReportPageTest, MarkdownOfTheReport) {
  const std::string html = MarkdownToHtml(
      "# Title\n\n- machine: x <y>\n- trials: 2\n\nCommands:\n\n```sh\npushgrasp eval --out "
      "a&b\n```\n\n"
      "## E1 `pile`\n\n| variant | stones |\n|---|---:|\n| push | **4.8** |\n| no_push | 3.0 |\n\n"
      "![plots/e1.png](plots/e1.png)\n\nsee [the paper](https://example.org/p) and [here](x.md)\n",
      "../");
  EXPECT_THAT(html, HasSubstr("<h1>Title</h1>"));
  EXPECT_THAT(html, HasSubstr("<ul>\n<li>machine: x &lt;y&gt;</li>\n<li>trials: 2</li>\n</ul>"));
  EXPECT_THAT(html, HasSubstr("<pre><code>pushgrasp eval --out a&amp;b\n</code></pre>"));
  EXPECT_THAT(html, HasSubstr("<h2>E1 <code>pile</code></h2>"));
  EXPECT_THAT(html, HasSubstr("<tr><th>variant</th><th>stones</th></tr>"));
  EXPECT_THAT(html, HasSubstr("<tr><td>push</td><td><strong>4.8</strong></td></tr>"));
  EXPECT_THAT(html, Not(HasSubstr("---")));
  EXPECT_THAT(html, HasSubstr("<img src=\"../plots/e1.png\" alt=\"plots/e1.png\">"));
  EXPECT_THAT(html,
              HasSubstr("<a href=\"https://example.org/p\">the paper</a>"));  // absolute: kept
  EXPECT_THAT(html, HasSubstr("<a href=\"../x.md\">here</a>"));
  EXPECT_THAT(html, HasSubstr("<p>Commands:</p>"));
}

TEST(ReportPageTest, UnclosedMarkupIsText) {
  EXPECT_EQ(MarkdownToHtml("a `b and **c and ![d](e"), "<p>a `b and **c and ![d](e</p>\n");
  EXPECT_EQ(MarkdownToHtml(""), "");
}

TEST(ReportPageTest, OneRowPerTrialWithItsReplay) {
  ReportPageInput in;
  in.title = "eval <e1>";
  ReportPageTrial ok;
  ok.result.id = "e1-push-s001";
  ok.result.experiment = "e1";
  ok.result.variant = "push";
  ok.result.seed = 1;
  ok.result.ok = true;
  ok.result.stones_total = 5;
  ok.result.stones_collected = 4;
  ok.result.grasps = 6;
  ok.result.grasp_failures = 2;
  ok.result.stop_reason = "workspace_empty";
  ok.replay_href = "trials/e1-push-s001/replay.html";
  ReportPageTrial failed;
  failed.result.id = "e1-no_push-s001";
  failed.result.reason = "killed by signal 9 <x>";
  failed.replay_note = "no log.jsonl";
  in.trials = {ok, failed};
  in.plot_hrefs = {"plots/a.png"};
  const std::string html = RenderReportPage(in);
  EXPECT_THAT(html, HasSubstr("<title>eval &lt;e1&gt;</title>"));
  EXPECT_THAT(html, HasSubstr("<td>e1-push-s001</td><td>e1</td><td>push</td><td>1</td><td>ok</td>"
                              "<td>4 / 5</td><td>6 (2)</td>"));
  EXPECT_THAT(html,
              HasSubstr("<a class=\"replay\" href=\"trials/e1-push-s001/replay.html\">replay</a>"));
  EXPECT_THAT(html, HasSubstr("failed: killed by signal 9 &lt;x&gt;"));
  EXPECT_THAT(html, HasSubstr("<span class=\"dim\">no log.jsonl</span>"));
  EXPECT_THAT(html, HasSubstr("<img src=\"plots/a.png\""));  // no report.md: the plots alone
  EXPECT_THAT(html, Not(HasSubstr("<script")));
  in.report_md = "# r\n";
  EXPECT_THAT(RenderReportPage(in), Not(HasSubstr("plots/a.png")));  // report.md shows its own
}

TEST(ReportPageTest, EscapeHtmlEscapesTheFiveSpecialCharacters) {
  EXPECT_EQ(EscapeHtml("<a href=\"x\">'&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;");
  EXPECT_EQ(EscapeHtml("plain"), "plain");
}

}  // namespace
}  // namespace pushgrasp::eval

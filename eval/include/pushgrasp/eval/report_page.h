#pragma once
// report.html of an eval (`pushgrasp view EVAL_DIR`): report.md as HTML (its tables, the plots it
// shows) and one row per trial linking to the trial's replay page. Pure: text in, text out.

#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/eval/results.h"

namespace pushgrasp::eval {

struct ReportPageTrial {
  TrialResult result;
  std::string replay_href;  ///< the replay page, relative to report.html; empty: none
  std::string replay_note;  ///< why there is none, or what is odd about it; may be empty
};

struct ReportPageInput {
  std::string title = "pushgrasp eval";
  std::string report_md;  ///< report.md's text; empty: none
  /// Where report.md's relative links point from the page ("" when the page is beside it, else
  /// a relative folder ending in '/').
  std::string report_md_base;
  std::vector<std::string> plot_hrefs;  ///< shown when report_md is empty (it shows them itself)
  std::vector<ReportPageTrial> trials;
};

/// The page (a complete HTML document, no scripts). Deterministic in its input.
std::string RenderReportPage(const ReportPageInput& input);

/// The Markdown that report.md uses as HTML: headings, paragraphs, "- " lists, pipe tables,
/// fenced code, images, `code` and **bold**; every other character is escaped. Relative image and
/// link targets get `base` in front.
std::string MarkdownToHtml(std::string_view markdown, std::string_view base = "");

/// `text` with &, <, >, " and ' as HTML entities.
std::string EscapeHtml(std::string_view text);

}  // namespace pushgrasp::eval

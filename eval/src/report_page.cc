#include "pushgrasp/eval/report_page.h"

#include <sstream>

#include "pushgrasp/eval/report.h"

namespace pushgrasp::eval {
namespace {

bool StartsWith(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool Relative(std::string_view target) {
  return !target.empty() && target.front() != '/' && target.front() != '#' &&
         target.find(':') == std::string_view::npos;
}

// `code`, **bold**, ![alt](src) and [text](href); everything else escaped.
std::string Inline(std::string_view s, std::string_view base) {
  std::string out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '`') {
      const std::size_t end = s.find('`', i + 1);
      if (end != std::string_view::npos) {
        out += "<code>" + EscapeHtml(s.substr(i + 1, end - i - 1)) + "</code>";
        i = end + 1;
        continue;
      }
    }
    if (StartsWith(s.substr(i), "**")) {
      const std::size_t end = s.find("**", i + 2);
      if (end != std::string_view::npos) {
        out += "<strong>" + Inline(s.substr(i + 2, end - i - 2), base) + "</strong>";
        i = end + 2;
        continue;
      }
    }
    const bool image = StartsWith(s.substr(i), "![");
    if (image || s[i] == '[') {
      const std::size_t open = i + (image ? 2 : 1);
      const std::size_t close = s.find("](", open);
      const std::size_t end = close == std::string_view::npos ? close : s.find(')', close + 2);
      if (end != std::string_view::npos) {
        const std::string_view text = s.substr(open, close - open);
        const std::string_view target = s.substr(close + 2, end - close - 2);
        const std::string href = EscapeHtml((Relative(target) ? std::string(base) : std::string()) +
                                            std::string(target));
        if (image) {
          out += "<img src=\"" + href + "\" alt=\"" + EscapeHtml(text) + "\">";
        } else {
          out += "<a href=\"" + href + "\">" + Inline(text, base) + "</a>";
        }
        i = end + 1;
        continue;
      }
    }
    out += EscapeHtml(s.substr(i, 1));
    ++i;
  }
  return out;
}

std::vector<std::string_view> Cells(std::string_view row) {
  row = Trim(row);
  if (!row.empty() && row.front() == '|') row.remove_prefix(1);
  if (!row.empty() && row.back() == '|') row.remove_suffix(1);
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= row.size(); ++i) {
    if (i == row.size() || row[i] == '|') {
      cells.push_back(Trim(row.substr(start, i - start)));
      start = i + 1;
    }
  }
  return cells;
}

bool SeparatorRow(std::string_view row) {
  for (const std::string_view c : Cells(row)) {
    if (c.empty() || c.find_first_not_of(":-") != std::string_view::npos) return false;
  }
  return true;
}

constexpr const char* kStyle =
    R"(body { font: 14px/1.45 system-ui, sans-serif; margin: 0 auto; max-width: 1200px;
  padding: 12px 20px; color: #1c1c24; }
table { border-collapse: collapse; margin: 8px 0 16px; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #eef; }
tr:nth-child(even) td { background: #f8f8fc; }
code, pre { background: #f2f2f6; border-radius: 3px; }
pre { padding: 8px; overflow-x: auto; }
img { max-width: 100%; border: 1px solid #ddd; margin: 4px 0; }
#trial-table td:nth-child(-n+3), #trial-table th:nth-child(-n+3),
#trial-table td:nth-child(n+10), #trial-table th:nth-child(n+10) { text-align: left; }
.failed { color: #b00; }
.dim { color: #777; }
)";

}  // namespace

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string MarkdownToHtml(std::string_view md, std::string_view base) {
  std::vector<std::string_view> lines;
  for (std::size_t pos = 0; pos <= md.size();) {
    std::size_t end = md.find('\n', pos);
    if (end == std::string_view::npos) end = md.size();
    lines.push_back(md.substr(pos, end - pos));
    pos = end + 1;
  }
  std::string out;
  std::string paragraph;
  const auto flush = [&] {
    if (!paragraph.empty()) out += "<p>" + paragraph + "</p>\n";
    paragraph.clear();
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = Trim(lines[i]);
    if (line.empty()) {
      flush();
      continue;
    }
    if (StartsWith(line, "```")) {
      flush();
      out += "<pre><code>";
      for (++i; i < lines.size() && !StartsWith(Trim(lines[i]), "```"); ++i) {
        out += EscapeHtml(lines[i]) + "\n";
      }
      out += "</code></pre>\n";
      continue;
    }
    if (line.front() == '#') {
      flush();
      const std::size_t level = std::min<std::size_t>(line.find_first_not_of('#'), 6);
      const std::string tag = "h" + std::to_string(level);
      out += "<" + tag + ">" + Inline(Trim(line.substr(level)), base) + "</" + tag + ">\n";
      continue;
    }
    if (StartsWith(line, "- ")) {
      flush();
      out += "<ul>\n";
      for (; i < lines.size() && StartsWith(Trim(lines[i]), "- "); ++i) {
        out += "<li>" + Inline(Trim(lines[i]).substr(2), base) + "</li>\n";
      }
      --i;
      out += "</ul>\n";
      continue;
    }
    if (line.front() == '|') {
      flush();
      out += "<table>\n";
      bool header = i + 1 < lines.size() && SeparatorRow(lines[i + 1]);
      for (; i < lines.size() && !Trim(lines[i]).empty() && Trim(lines[i]).front() == '|'; ++i) {
        if (SeparatorRow(lines[i])) continue;
        const char* cell = header ? "th" : "td";
        out += "<tr>";
        for (const std::string_view c : Cells(lines[i])) {
          out += std::string("<") + cell + ">" + Inline(c, base) + "</" + cell + ">";
        }
        out += "</tr>\n";
        header = false;
      }
      --i;
      out += "</table>\n";
      continue;
    }
    if (!paragraph.empty()) paragraph += "\n";
    paragraph += Inline(line, base);
  }
  flush();
  return out;
}

std::string RenderReportPage(const ReportPageInput& in) {
  std::ostringstream out;
  out << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << EscapeHtml(in.title) << "</title>\n<style>\n"
      << kStyle << "</style>\n</head>\n<body>\n";
  out << "<h1>" << EscapeHtml(in.title) << "</h1>\n";
  out << "<p>Trials and their 3D replays below; the report (report.md) after them.</p>\n";
  out << "<h2 id=\"trials\">Trials and their replays</h2>\n";
  if (in.trials.empty()) {
    out << "<p class=\"dim\">No results.csv rows.</p>\n";
  } else {
    out << "<table "
           "id=\"trial-table\">\n<tr><th>trial</th><th>experiment</th><th>variant</th><th>seed</th>"
           "<th>status</th><th>stones</th><th>grasps (failed)</th><th>pushes (failed)</th>"
           "<th>actions</th><th>stop</th><th>replay</th></tr>\n";
    for (const ReportPageTrial& t : in.trials) {
      const TrialResult& r = t.result;
      out << "<tr><td>" << EscapeHtml(r.id) << "</td><td>" << EscapeHtml(r.experiment)
          << "</td><td>" << EscapeHtml(r.variant) << "</td><td>" << r.seed << "</td>";
      if (r.ok) {
        out << "<td>ok</td><td>" << r.stones_collected << " / " << r.stones_total << "</td><td>"
            << r.grasps << " (" << r.grasp_failures << ")</td><td>" << r.pushes << " ("
            << r.push_failures << ")</td><td>" << r.actions << "</td><td>"
            << EscapeHtml(r.stop_reason) << "</td>";
      } else {
        out << "<td class=\"failed\">failed: " << EscapeHtml(r.reason)
            << "</td><td>–</td><td>–</td><td>–</td><td>–</td><td>–</td>";
      }
      out << "<td>";
      if (!t.replay_href.empty()) {
        out << "<a class=\"replay\" href=\"" << EscapeHtml(t.replay_href) << "\">replay</a>";
      }
      if (!t.replay_note.empty()) {
        out << (t.replay_href.empty() ? "" : " ") << "<span class=\"dim\">"
            << EscapeHtml(t.replay_note) << "</span>";
      }
      out << "</td></tr>\n";
    }
    out << "</table>\n";
  }
  if (!in.report_md.empty()) {
    out << "<hr>\n" << MarkdownToHtml(in.report_md, in.report_md_base);
  } else {
    out << "<p class=\"dim\">No report.md.</p>\n";
    if (!in.plot_hrefs.empty()) out << "<h2>Plots</h2>\n";
    for (const std::string& p : in.plot_hrefs) {
      out << "<p><img src=\"" << EscapeHtml(p) << "\" alt=\"" << EscapeHtml(p) << "\"></p>\n";
    }
  }
  out << "</body>\n</html>\n";
  return out.str();
}

}  // namespace pushgrasp::eval

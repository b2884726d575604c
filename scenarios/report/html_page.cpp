#include "scenarios/report/html_page.hpp"

#include <cmath>
#include <cstdio>

namespace mite::scenarios::html {

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double value, int significant_digits) {
  if (!std::isfinite(value)) return "n/a";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", significant_digits, value);
  return buf;
}

std::string value_text(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number()) return number(value.get<double>());
  if (value.is_null()) return "null";
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::string out = "<table>";
  bool any_header = false;
  for (const auto& h : header) any_header = any_header || !h.empty();
  if (any_header) {
    out += "<thead><tr>";
    for (const auto& h : header) out += "<th>" + h + "</th>";
    out += "</tr></thead>";
  }
  out += "<tbody>\n";
  for (const auto& row : rows) {
    out += "<tr>";
    for (const auto& cell : row) out += "<td>" + cell + "</td>";
    out += "</tr>\n";
  }
  return out + "</tbody></table>\n";
}

std::string page(const std::string& title, const std::string& body_html) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" + escape(title) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:1.5em auto;max-width:1100px;color:#222;padding:0 1em}\n"
         "h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:1.6em}h3{font-size:1.05em}\n"
         "table{border-collapse:collapse;margin:0.6em 0;font-size:0.85em}\n"
         "th,td{border:1px solid #ccc;padding:0.2em 0.5em;text-align:left;vertical-align:top}\n"
         "th{background:#f0f0f0}td.num{text-align:right;font-variant-numeric:tabular-nums}\n"
         "code{font-size:0.9em}figure{margin:0.8em 0}figcaption{font-size:0.85em;color:#555}\n"
         ".thumbs img{width:128px;image-rendering:pixelated;margin:2px;border:1px solid #ccc}\n"
         ".muted{color:#777}.wide{overflow-x:auto}\n"
         // Narrow screens: plots shrink to the width (they keep their proportions), tables
         // scroll sideways rather than push the page wider, long values wrap.
         "svg.plot{max-width:100%;height:auto}\n"
         "table{display:block;max-width:100%;overflow-x:auto}td{overflow-wrap:break-word}\n"
         "@media (min-width:700px){td:first-child{white-space:nowrap}}\n"
         "</style>\n</head>\n<body>\n" +
         body_html + "</body>\n</html>\n";
}

}  // namespace mite::scenarios::html

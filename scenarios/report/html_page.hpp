#pragma once
// Building blocks of mite's self-contained HTML pages (report.html, summary.html): escaping,
// number formatting that is the same on every run, and the page skeleton with its inline CSS.
// Pages carry no scripts and load nothing from the network.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mite::scenarios::html {

// Escapes &, <, >, " and ' for text and attribute values.
std::string escape(const std::string& text);
// A short, locale-independent rendering of a number (`%.6g`; non-finite as "n/a").
std::string number(double value, int significant_digits = 6);
// A JSON value as a table cell shows it: strings without quotes, numbers via number(), the rest as compact JSON.
std::string value_text(const nlohmann::json& value);

// `<table>` with a header row (left out when every header is empty); cells are already HTML.
std::string table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

// The whole document: title, the shared stylesheet, then `body_html`.
std::string page(const std::string& title, const std::string& body_html);

}  // namespace mite::scenarios::html

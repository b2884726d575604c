#pragma once
// Text that came from a user or a file (JSON keys, names, paths) made safe to print on a
// terminal: control bytes (NUL, ESC, BEL, newlines, DEL), C1 controls and bytes that are not
// UTF-8 are written as escapes (\x1b, \n, \x00, ...), so a key cannot cut a message short,
// recolour or retitle the terminal, or forge a line of output. Used by the problem formatter
// (scenarios/config/json_reader.hpp) and by every message that echoes user text; the CLI passes every
// message it prints through it once more (keeping the line breaks of multi-line messages).
#include <string>
#include <string_view>

namespace mite::sim {

enum class LineBreaks { escape, keep };

std::string printable(std::string_view text, LineBreaks line_breaks = LineBreaks::escape);

}  // namespace mite::sim

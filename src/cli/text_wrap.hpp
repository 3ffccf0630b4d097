// Text for a terminal: the width to wrap to, and wrapping that keeps a line's hanging
// indent (the column a help entry's description or a report row's text starts at).
#pragma once
#include <cstddef>
#include <string>

namespace glp::cli {

/// The width text is wrapped to: $COLUMNS when it is a number of at least 40, else the
/// width of the terminal `fd` is (when it is one), else 100.
size_t terminalWidth(int fd = 1);

/// Whether messages to `fd` are wrapped: when it is a terminal or $COLUMNS is set. Into a
/// pipe or a log a message stays one line, for grep.
bool wrapMessages(int fd);

/// An error message for the terminal: wrapped to the width, and each clause after "; "
/// that is a long list ("known: a, b, c, ...") on lines of its own, indented.
std::string formatMessage(const std::string& message, size_t width);

/// `text` with every line longer than `width` columns (UTF-8 characters) broken at spaces.
/// The continuation lines are indented to where the line's text after its first gap of
/// two or more spaces begins (a help entry's description, a report row's values) when
/// that lies within the first half of `width`, else at the line's own indent when that is
/// 8 or more (a column's text), else two columns past it. A word longer than the room is left whole. Lines that fit are unchanged.
std::string wrapText(const std::string& text, size_t width);

}  // namespace glp::cli

#include "cli/text_wrap.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdlib>
#include <algorithm>
#include <sstream>
#include <vector>

namespace glp::cli {
namespace {

size_t columns(const std::string& s, size_t from = 0, size_t to = std::string::npos) {
  size_t n = 0;
  for (size_t i = from; i < s.size() && i < to; ++i) n += (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80;
  return n;
}

/// Byte offset where the hanging indent's text starts, or npos.
size_t hangingStart(const std::string& line, size_t indent) {
  const size_t text = line.find_first_not_of(' ', indent == 0 ? 0 : indent);
  if (text == std::string::npos) return std::string::npos;
  const size_t gap = line.find("  ", text);
  if (gap == std::string::npos) return std::string::npos;
  return line.find_first_not_of(' ', gap);
}

void wrapLine(const std::string& line, size_t width, std::string& out) {
  if (columns(line) <= width) {
    out += line;
    return;
  }
  const size_t indent = line.find_first_not_of(' ');
  if (indent == std::string::npos) {
    out += line;
    return;
  }
  // A line indented far already continues a column (a help entry's long default): it keeps it.
  size_t hang = indent >= 8 ? indent : indent + 2;
  if (const size_t h = hangingStart(line, indent); h != std::string::npos && columns(line, 0, h) <= width / 2)
    hang = columns(line, 0, h);
  std::string current = line.substr(0, indent);
  size_t current_cols = indent;
  bool first_word = true;
  // Words, each with the spaces that came before it (kept on the line, dropped at a break).
  size_t i = indent;
  while (i < line.size()) {
    const size_t sp_end = line.find_first_not_of(' ', i);
    if (sp_end == std::string::npos) break;
    const size_t word_end = std::min(line.find(' ', sp_end), line.size());
    const std::string spaces = line.substr(i, sp_end - i);
    const std::string word = line.substr(sp_end, word_end - sp_end);
    const size_t wc = columns(word);
    if (!first_word && current_cols + spaces.size() + wc > width) {
      out += current + "\n";
      current = std::string(hang, ' ') + word;
      current_cols = hang + wc;
    } else {
      current += spaces + word;
      current_cols += spaces.size() + wc;
    }
    first_word = false;
    i = word_end;
  }
  out += current;
}

}  // namespace

size_t terminalWidth(int fd) {
  if (const char* c = std::getenv("COLUMNS"); c && *c) {
    char* end = nullptr;
    const long v = std::strtol(c, &end, 10);
    if (end && *end == '\0' && v >= 40 && v <= 10000) return static_cast<size_t>(v);
  }
  if (::isatty(fd)) {
    winsize ws{};
    if (::ioctl(fd, TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 40) return ws.ws_col;
  }
  return 100;
}

std::string wrapText(const std::string& text, size_t width) {
  std::string out;
  out.reserve(text.size() + text.size() / 16);
  size_t start = 0;
  while (start <= text.size()) {
    const size_t nl = text.find('\n', start);
    const std::string line = text.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
    wrapLine(line, width, out);
    if (nl == std::string::npos) break;
    out += '\n';
    start = nl + 1;
  }
  return out;
}

bool wrapMessages(int fd) {
  const char* c = std::getenv("COLUMNS");
  return (c && *c) || ::isatty(fd);
}

std::string formatMessage(const std::string& message, size_t width) {
  // Clauses separated by "; " outside parentheses and quotes.
  std::vector<std::string> clauses;
  int depth = 0;
  bool quoted = false;
  size_t start = 0;
  for (size_t i = 0; i < message.size(); ++i) {
    const char ch = message[i];
    if (ch == '\'') quoted = !quoted;
    else if (!quoted && ch == '(') ++depth;
    else if (!quoted && ch == ')') depth = std::max(0, depth - 1);
    else if (!quoted && depth == 0 && ch == ';' && i + 1 < message.size() && message[i + 1] == ' ') {
      clauses.push_back(message.substr(start, i - start));
      start = i + 2;
    }
  }
  clauses.push_back(message.substr(start));
  auto isList = [](const std::string& c) {
    size_t commas = 0;
    for (size_t p = c.find(", "); p != std::string::npos; p = c.find(", ", p + 2)) ++commas;
    return commas >= 5;
  };
  std::string out = clauses[0];
  for (size_t k = 1; k < clauses.size(); ++k) {
    if (isList(clauses[k]) || columns(out) > width) out += ";\n  " + clauses[k];
    else out += "; " + clauses[k];
  }
  // A wrapped line continues two columns past its own indent (a message has no column gap).
  return wrapText(out, width);
}

}  // namespace glp::cli

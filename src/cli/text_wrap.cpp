#include "cli/text_wrap.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>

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
  size_t hang = indent + 2;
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

size_t terminalWidth() {
  if (const char* c = std::getenv("COLUMNS"); c && *c) {
    char* end = nullptr;
    const long v = std::strtol(c, &end, 10);
    if (end && *end == '\0' && v >= 40 && v <= 10000) return static_cast<size_t>(v);
  }
  if (::isatty(STDOUT_FILENO)) {
    winsize ws{};
    if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 40) return ws.ws_col;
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

}  // namespace glp::cli

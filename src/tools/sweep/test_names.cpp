#include "tools/sweep/test_names.hpp"

#include "tools/sweep/cases.hpp"

namespace glp::cases {
namespace {

bool lower(char c) { return c >= 'a' && c <= 'z'; }
bool digit(char c) { return c >= '0' && c <= '9'; }
bool camel(char c) { return c >= 'a' && c <= 'y'; }        // a letter a '.' or '-' before it may mark
bool marked(char c) { return c >= 'A' && c <= 'Y'; }       // such a letter, written upper case
char upper(char c) { return char(c - 'a' + 'A'); }
char unupper(char c) { return char(c - 'A' + 'a'); }

void escape(std::string& out, unsigned char c) {
  static const char* hex = "0123456789ABCDEF";
  out += "ZZ";
  out += hex[c >> 4];
  out += hex[c & 15];
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::string encodePart(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const char next = i + 1 < s.size() ? s[i + 1] : '\0';
    const bool after_underscore = !out.empty() && out.back() == '_';
    if (lower(c) || digit(c)) {
      out += c;
    } else if (c == '_') {
      // Never two in a row (the "__" between a test's case and evaluator is then the only
      // one) and never last (so that the separator cannot start a character early).
      if (after_underscore || i + 1 == s.size()) escape(out, '_');
      else out += '_';
    } else if (c == '.' && camel(next)) {
      out += '_';
      out += upper(next);
      ++i;
    } else if (c == '-' && camel(next) && !out.empty() && !after_underscore) {
      out += upper(next);
      ++i;
    } else if (c == '-' && digit(next)) {
      out += 'Z';
      out += next;
      ++i;
    } else {
      escape(out, static_cast<unsigned char>(c));
    }
  }
  return out;
}

std::optional<std::string> decodePart(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const char next = i + 1 < s.size() ? s[i + 1] : '\0';
    if (lower(c) || digit(c)) {
      out += c;
    } else if (c == '_' && marked(next)) {
      out += '.';
      out += unupper(next);
      ++i;
    } else if (c == '_') {
      out += '_';
    } else if (marked(c)) {
      out += '-';
      out += unupper(c);
    } else if (c == 'Z' && digit(next)) {
      out += '-';
      out += next;
      ++i;
    } else if (c == 'Z' && next == 'Z' && i + 3 < s.size() && hexValue(s[i + 2]) >= 0 && hexValue(s[i + 3]) >= 0) {
      out += char(hexValue(s[i + 2]) * 16 + hexValue(s[i + 3]));
      i += 3;
    } else {
      return std::nullopt;
    }
  }
  // Only what encodePart writes: the same text has one spelling.
  if (encodePart(out) != s) return std::nullopt;
  return out;
}

TestName testNameOf(const std::string& case_name, const std::string& evaluator) {
  const std::string group = groupOf(case_name);
  const std::string rest = group.size() < case_name.size() ? case_name.substr(group.size() + 1) : std::string();
  TestName n;
  n.suite = encodePart(group);
  if (!n.suite.empty() && lower(n.suite[0]) && camel(n.suite[0])) n.suite[0] = upper(n.suite[0]);
  n.test = encodePart(rest) + "__" + encodePart(evaluator);
  return n;
}

std::optional<CaseAndEvaluator> parseTestName(const std::string& suite, const std::string& test) {
  if (suite.empty()) return std::nullopt;
  std::string group_code = suite;
  if (marked(group_code[0])) group_code[0] = unupper(group_code[0]);
  else if (camel(group_code[0])) return std::nullopt;  // testNameOf writes that letter upper case
  // The separator: the first "__" that is not a '_' and the ".x" of a marked letter.
  size_t sep = std::string::npos;
  for (size_t k = 0; k + 1 < test.size(); ++k)
    if (test[k] == '_' && test[k + 1] == '_' && !(k + 2 < test.size() && marked(test[k + 2]))) {
      sep = k;
      break;
    }
  if (sep == std::string::npos) return std::nullopt;
  const auto group = decodePart(group_code), rest = decodePart(test.substr(0, sep)),
             evaluator = decodePart(test.substr(sep + 2));
  if (!group || !rest || !evaluator || evaluator->empty()) return std::nullopt;
  CaseAndEvaluator r{rest->empty() ? *group : *group + "." + *rest, *evaluator};
  // Only names testNameOf gives (a group that is not the case's group is another spelling).
  const TestName again = testNameOf(r.case_name, r.evaluator);
  if (again.suite != suite || again.test != test) return std::nullopt;
  return r;
}

std::optional<CaseAndEvaluator> parseTestName(const std::string& full_name) {
  const size_t dot = full_name.find('.');
  if (dot == std::string::npos) return std::nullopt;
  return parseTestName(full_name.substr(0, dot), full_name.substr(dot + 1));
}

}  // namespace glp::cases

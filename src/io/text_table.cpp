#include "text_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

namespace {

std::string
trim(const std::string& s)
{
  const char* ws = " \t\r\n";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos)
    return {};
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

} // namespace

std::vector<TextLine>
readTextLines(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot open file");
  std::vector<TextLine> lines;
  std::string raw;
  std::size_t number = 0;
  while (std::getline(in, raw)) {
    ++number;
    std::string t = trim(raw);
    if (t.empty() || t[0] == '#')
      continue;
    lines.push_back({number, std::move(t)});
  }
  if (in.bad())
    throw std::runtime_error(path + ": read error");
  return lines;
}

std::vector<std::string>
splitFields(const std::string& text, char delim)
{
  std::vector<std::string> out;
  if (delim == ' ') {
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && (text[i] == ' ' || text[i] == '\t'))
        ++i;
      if (i >= text.size())
        break;
      std::size_t j = i;
      while (j < text.size() && text[j] != ' ' && text[j] != '\t')
        ++j;
      out.push_back(text.substr(i, j - i));
      i = j;
    }
    return out;
  }
  std::size_t start = 0;
  while (true) {
    const auto pos = text.find(delim, start);
    out.push_back(trim(text.substr(start, pos - start)));
    if (pos == std::string::npos)
      break;
    start = pos + 1;
  }
  return out;
}

std::vector<std::string>
splitExactly(const std::string& text,
             char delim,
             std::size_t n,
             const std::string& where)
{
  auto fields = splitFields(text, delim);
  if (fields.size() != n)
    throw std::runtime_error(where + ": expected " + std::to_string(n)
                             + " fields, found " + std::to_string(fields.size()));
  return fields;
}

double
parseDouble(const std::string& token, const std::string& where, const std::string& what)
{
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+')
    ++b;
  double v = 0.0;
  const auto r = std::from_chars(b, e, v);
  if (token.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
    throw std::runtime_error(where + ": " + what + " '" + token
                             + "' is not a finite number");
  return v;
}

long long
parseInt(const std::string& token, const std::string& where, const std::string& what)
{
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+')
    ++b;
  long long v = 0;
  const auto r = std::from_chars(b, e, v);
  if (token.empty() || r.ec != std::errc() || r.ptr != e)
    throw std::runtime_error(where + ": " + what + " '" + token
                             + "' is not an integer");
  return v;
}

std::string
formatDouble(double v)
{
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string
at(const std::string& path, std::size_t line)
{
  return path + ":" + std::to_string(line);
}

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp

#include "findpath/core/format.hpp"

#include "normalization.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>

namespace findpath {

std::string formatNumber(double v, int significant) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string shortestNumber(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

double onStepGrid(double t, double step) {
  if (!(step > 0.0) || !std::isfinite(t) || t < 0.0) return t;
  const double steps = std::round(t / step);
  if (!(std::abs(t / step - steps) <= 1e-6) || steps > 1e15) return t;
  // The step as digits times a power of ten ("2.5e-06": 25 and -7), the digits times k.
  const std::string text = shortestNumber(step);
  const size_t e = text.find('e');
  std::string digits;
  int exponent = e == std::string::npos ? 0 : std::stoi(text.substr(e + 1));
  bool fraction = false;
  for (size_t i = 0; i < std::min(e, text.size()); ++i) {
    if (text[i] == '.') {
      fraction = true;
    } else {
      digits += text[i];
      exponent -= fraction;
    }
  }
  auto k = static_cast<unsigned long long>(steps);
  std::string product;
  unsigned long long carry = 0;
  for (size_t i = digits.size(); i-- > 0;) {
    carry += static_cast<unsigned long long>(digits[i] - '0') * k;
    product.insert(product.begin(), static_cast<char>('0' + carry % 10));
    carry /= 10;
  }
  for (; carry > 0; carry /= 10)
    product.insert(product.begin(), static_cast<char>('0' + carry % 10));
  product += "e" + std::to_string(exponent);
  double v = t;
  std::from_chars(product.data(), product.data() + product.size(), v);
  return v;
}

std::pair<char32_t, size_t> utf8CodePoint(const std::string& text, size_t at) {
  const auto b = static_cast<unsigned char>(text[at]);
  const size_t n = b < 0x80           ? 1
                   : (b >> 5) == 0x6  ? 2
                   : (b >> 4) == 0xe  ? 3
                   : (b >> 3) == 0x1e ? 4
                                      : 0;
  if (n == 0 || at + n > text.size()) return {b, 1};
  char32_t c = n == 1 ? b : b & (0x7f >> n);
  for (size_t k = 1; k < n; ++k) {
    const auto next = static_cast<unsigned char>(text[at + k]);
    if ((next >> 6) != 0x2) return {b, 1};
    c = (c << 6) | (next & 0x3f);
  }
  return {c, n};
}

namespace {

// Unicode's East Asian Wide and Fullwidth blocks and the emoji, coarsely; zero-width marks.
int columnsOf(char32_t c) {
  if ((c >= 0x300 && c <= 0x36f) || (c >= 0x200b && c <= 0x200f) || (c >= 0xfe00 && c <= 0xfe0f) ||
      (c >= 0x1f3fb && c <= 0x1f3ff) || (c >= 0xe0020 && c <= 0xe007f)) {
    return 0;
  }
  const bool wide = (c >= 0x1100 && c <= 0x115f) || (c >= 0x2e80 && c <= 0x303e) ||
                    (c >= 0x3041 && c <= 0x33ff) || (c >= 0x3400 && c <= 0x4dbf) ||
                    (c >= 0x4e00 && c <= 0x9fff) || (c >= 0xa000 && c <= 0xa4cf) ||
                    (c >= 0xac00 && c <= 0xd7a3) || (c >= 0xf900 && c <= 0xfaff) ||
                    (c >= 0xfe30 && c <= 0xfe4f) || (c >= 0xff00 && c <= 0xff60) ||
                    (c >= 0xffe0 && c <= 0xffe6) || (c >= 0x1f300 && c <= 0x1f64f) ||
                    (c >= 0x1f680 && c <= 0x1f6ff) || (c >= 0x1f900 && c <= 0x1faff) ||
                    (c >= 0x20000 && c <= 0x3fffd);
  return wide ? 2 : 1;
}

}  // namespace

void appendUtf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xc0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3f));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xe0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (c & 0x3f));
  } else {
    out += static_cast<char>(0xf0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3f));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (c & 0x3f));
  }
}

namespace {

// c decomposed into `out`, recursively (U+1EA5 is U+00E2 and an acute, U+00E2 is a and a
// circumflex).
void decompose(char32_t c, std::string& out) {
  const auto [base, mark] = decomposition(c);
  if (mark == 0) {
    appendUtf8(out, c);
    return;
  }
  decompose(base, out);
  appendUtf8(out, mark);
}

}  // namespace

std::string decomposedLetters(const std::string& utf8) {
  std::string out;
  for (size_t at = 0; at < utf8.size();) {
    const auto [c, n] = utf8CodePoint(utf8, at);
    if (n == 1) {
      out += utf8[at];  // ASCII, or a malformed byte as it is
    } else {
      decompose(c, out);
    }
    at += n;
  }
  return out;
}

int textColumns(const std::string& utf8) {
  int columns = 0;
  for (size_t at = 0; at < utf8.size();) {
    const auto [c, n] = utf8CodePoint(utf8, at);
    columns += columnsOf(c);
    at += n;
  }
  return columns;
}

std::string shortenText(const std::string& utf8, int columns) {
  if (textColumns(utf8) <= columns) return utf8;
  if (columns < 1) return "";
  // The letters with their columns, so that the cut falls between letters.
  std::vector<std::pair<std::string, int>> letters;
  for (size_t at = 0; at < utf8.size();) {
    const auto [c, n] = utf8CodePoint(utf8, at);
    letters.push_back({utf8.substr(at, n), columnsOf(c)});
    at += n;
  }
  // Two thirds of what is left for the start, which tells names apart most often.
  const int room = columns - 1;
  int head = (2 * room + 2) / 3, tail = room - head;
  std::string start, end;
  size_t i = 0;
  for (; i < letters.size() && letters[i].second <= head; ++i) {
    head -= letters[i].second;
    start += letters[i].first;
  }
  tail += head;
  for (size_t j = letters.size(); j-- > i && letters[j].second <= tail;) {
    tail -= letters[j].second;
    end.insert(0, letters[j].first);
  }
  return start + "\u2026" + end;
}

std::string countOf(long long n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

int editDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diag = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string nearestWord(const std::string& word, const std::vector<std::string>& candidates,
                        int maxEdits) {
  std::string best;
  int bestDistance = maxEdits + 1;
  for (const std::string& c : candidates) {
    const int d = editDistance(word, c);
    if (d < bestDistance) bestDistance = d, best = c;
  }
  return best;
}

std::string formatBytes(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[64];
  if (u == 0) {
    std::snprintf(buf, sizeof buf, "%.0f bytes", bytes);
  } else {
    std::snprintf(buf, sizeof buf, bytes < 10.0 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  }
  return buf;
}

}  // namespace findpath

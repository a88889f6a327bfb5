#include "findpath/core/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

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

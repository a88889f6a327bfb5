// Numbers as findpath writes them, in messages, reports and files: one formatter for all.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace findpath {

// %.<significant>g: "6.055", "1e+07", "40".
std::string formatNumber(double v, int significant = 4);

// The shortest text that reads back to the same double ("0.1", "6.0554123"): for files.
std::string shortestNumber(double v);

// t as the step grid reads where t is k steps (within a millionth of a step): the decimal
// product of k and the step's shortest text, 164 * 0.01 = 1.64, where the double product is
// 1.6400000000000001. Any other t as it is.
double onStepGrid(double t, double step);

// "1 object", "2 objects": n and the word for that many.
std::string countOf(long long n, const std::string& one, const std::string& many);

// The code point starting at text[at] and its length in bytes; a byte that starts no valid
// sequence is returned as itself, of length 1 (so a code point >= 0x80 of length 1 is malformed).
std::pair<char32_t, size_t> utf8CodePoint(const std::string& text, size_t at);
// c appended to `out` as UTF-8.
void appendUtf8(std::string& out, char32_t c);

// The columns a terminal gives UTF-8 text: 2 for East Asian wide letters and emoji, 0 for
// combining marks, joiners and variation selectors, 1 for the rest (a malformed byte counts 1).
int textColumns(const std::string& utf8);

// `utf8` in at most `columns` columns: as it is if it fits, else its start and end around an
// ellipsis ("sphere-swap-…-800"), never cutting a letter; empty if `columns` < 1.
std::string shortenText(const std::string& utf8, int columns);

// "1.5 GiB", "730 MiB", "4 KiB", "12 bytes".
std::string formatBytes(double bytes);

// Levenshtein's distance: the fewest insertions, deletions and substitutions from a to b.
int editDistance(const std::string& a, const std::string& b);

// The candidate nearest to a misspelt word, if one is at most maxEdits away (else empty): the
// "did you mean" of every message about a name (commands, scenario keys).
std::string nearestWord(const std::string& word, const std::vector<std::string>& candidates,
                        int maxEdits = 2);

}  // namespace findpath

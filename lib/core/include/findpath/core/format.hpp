// Numbers as findpath writes them, in messages, reports and files: one formatter for all.
#pragma once

#include <string>
#include <vector>

namespace findpath {

// %.<significant>g: "6.055", "1e+07", "40".
std::string formatNumber(double v, int significant = 4);

// The shortest text that reads back to the same double ("0.1", "6.0554123"): for files.
std::string shortestNumber(double v);

// "1 object", "2 objects": n and the word for that many.
std::string countOf(long long n, const std::string& one, const std::string& many);

// "1.5 GiB", "730 MiB", "4 KiB", "12 bytes".
std::string formatBytes(double bytes);

// Levenshtein's distance: the fewest insertions, deletions and substitutions from a to b.
int editDistance(const std::string& a, const std::string& b);

// The candidate nearest to a misspelt word, if one is at most maxEdits away (else empty): the
// "did you mean" of every message about a name (commands, scenario keys).
std::string nearestWord(const std::string& word, const std::vector<std::string>& candidates,
                        int maxEdits = 2);

}  // namespace findpath

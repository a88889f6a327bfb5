// Numbers as findpath writes them, in messages, reports and files: one formatter for all.
#pragma once

#include <string>

namespace findpath {

// %.<significant>g: "6.055", "1e+07", "40".
std::string formatNumber(double v, int significant = 4);

// The shortest text that reads back to the same double ("0.1", "6.0554123"): for files.
std::string shortestNumber(double v);

// %.<decimals>f: "2.17".
std::string fixedNumber(double v, int decimals);

// "1.5 GiB", "730 MiB", "4 KiB", "12 bytes".
std::string formatBytes(double bytes);

}  // namespace findpath

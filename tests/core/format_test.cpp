// Numbers and counts as findpath writes them.
#include <catch2/catch.hpp>

#include "findpath/core/format.hpp"

using namespace findpath;

TEST_CASE("A time on the step grid reads as the grid's decimal", "[format]") {
  CHECK(164 * 0.01 != 1.64);
  CHECK(onStepGrid(164 * 0.01, 0.01) == 1.64);
  CHECK(shortestNumber(onStepGrid(2024 * 0.01, 0.01)) == "20.24");
  CHECK(onStepGrid(3 * 2.5e-6, 2.5e-6) == 7.5e-6);
  CHECK(onStepGrid(0.0, 0.01) == 0.0);
  // A sum of grid times (a flowtime) is on the grid too.
  CHECK(onStepGrid(0.1 + 0.2, 0.1) == 0.3);
  // Off the grid (a shortened last step, a Bullet substep): as it is.
  CHECK(onStepGrid(40.0 + 0.01 / 8, 0.01) == 40.0 + 0.01 / 8);
  CHECK(onStepGrid(40.0, 0.3) == 40.0);
}

TEST_CASE("A count says one thing in the singular", "[format]") {
  CHECK(countOf(1, "object", "objects") == "1 object");
  CHECK(countOf(0, "object", "objects") == "0 objects");
  CHECK(countOf(2, "body", "bodies") == "2 bodies");
}

TEST_CASE("Text is measured in a terminal's columns and shortened between letters", "[format]") {
  CHECK(textColumns("A1") == 2);
  CHECK(textColumns("\u03a91-\u00e9t\u00e9") == 6);
  CHECK(textColumns("\u63a2\u6d4b1") == 5);  // two wide letters and a digit
  CHECK(textColumns("\U0001f680") == 2);     // an emoji
  CHECK(textColumns("e\u0301") == 1);        // a combining accent takes no column
  CHECK(shortenText("sphere-swap-800", 15) == "sphere-swap-800");
  CHECK(shortenText("sphere-swap-of-eight-hundred", 12) == "sphere-s\u2026red");
  CHECK(textColumns(shortenText("sphere-swap-of-eight-hundred", 12)) == 12);
  // A wide letter is never cut in half: 7 columns hold three of them and the ellipsis.
  const std::string wide = shortenText("\u63a2\u6d4b\u63a2\u6d4b\u63a2\u6d4b", 8);
  CHECK(wide == "\u63a2\u6d4b\u2026\u6d4b");
  CHECK(textColumns(wide) <= 8);
  CHECK(shortenText("abc", 0).empty());
  CHECK(shortenText("abcdef", 1) == "\u2026");
}

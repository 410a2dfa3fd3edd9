// Messages quote user text: printable_line keeps well-formed UTF-8 and escapes
// control characters and stray bytes, so every error stays one line.
#include <gtest/gtest.h>

#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

using microcomp::printable_line;
using microcomp::utf8_sequence_at;

TEST(PrintableLine, KeepsTextAndEscapesControlCharacters) {
  EXPECT_EQ(printable_line("0.21 mm"), "0.21 mm");
  EXPECT_EQ(printable_line("a\nb\tc\rd"), "a\\nb\\tc\\rd");
  EXPECT_EQ(printable_line(std::string("x\0y", 3)), "x\\x00y");
  EXPECT_EQ(printable_line("\x1b[31m"), "\\x1b[31m");
  EXPECT_EQ(printable_line("\x7f"), "\\x7f");
}

TEST(PrintableLine, KeepsUtf8AndEscapesMalformedBytes) {
  EXPECT_EQ(printable_line("\xc2\xb5m 25\xc2\xb0"), "\xc2\xb5m 25\xc2\xb0");  // µm 25°
  EXPECT_EQ(printable_line("\xf0\x9f\x98\x80"), "\xf0\x9f\x98\x80");          // U+1F600
  EXPECT_EQ(printable_line("\xff\xfe"), "\\xff\\xfe");                        // not UTF-8
  EXPECT_EQ(printable_line("\xc0\xaf"), "\\xc0\\xaf");                        // overlong '/'
  EXPECT_EQ(printable_line("\xed\xa0\x80"), "\\xed\\xa0\\x80");               // a surrogate
  EXPECT_EQ(printable_line("ab\xe2\x82"), "ab\\xe2\\x82");                    // truncated
}

TEST(Utf8SequenceAt, LengthsOfEachForm) {
  const std::string s = "a\xc2\xb5\xe2\x82\xac\xf0\x9f\x98\x80";
  EXPECT_EQ(utf8_sequence_at(s, 0), 1u);
  EXPECT_EQ(utf8_sequence_at(s, 1), 2u);
  EXPECT_EQ(utf8_sequence_at(s, 3), 3u);
  EXPECT_EQ(utf8_sequence_at(s, 6), 4u);
  EXPECT_EQ(utf8_sequence_at(s, 2), 0u);  // a continuation byte starts nothing
  EXPECT_TRUE(microcomp::valid_utf8(s));
  EXPECT_FALSE(microcomp::valid_utf8(s.substr(0, 5)));
}

TEST(InputErrorMessage, IsOneLineWhateverTheInputHeld) {
  const microcomp::InputError e("thickness", "bad unit 'm\nm\xff'", "dev.yaml:3:5");
  EXPECT_STREQ(e.what(), "dev.yaml:3:5: thickness: bad unit 'm\\nm\\xff'");
  EXPECT_EQ(e.message(), "bad unit 'm\nm\xff'");  // the parts are kept as given
}

// terminal_safe (client/terminal_text.h): what the CLI prints from the store cannot drive the
// terminal. Each escape below would change colours, set the window title, reorder the line or
// break the encoding if printed raw; each must come out as visible, inert text.
#include "terminal_text.h"

#include <gtest/gtest.h>

using furrow::client::terminal_safe;

TEST(TerminalText, ControlBidiAndBrokenBytesBecomeVisibleEscapes) {
  EXPECT_EQ(terminal_safe("gang \x1b[31mred\x1b[0m"), "gang \\x1b[31mred\\x1b[0m");
  EXPECT_EQ(terminal_safe("t\x1b]0;owned\x07"), "t\\x1b]0;owned\\x07");
  EXPECT_EQ(terminal_safe(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(terminal_safe("x\x7fy"), "x\\x7fy");
  EXPECT_EQ(terminal_safe("C1 \xc2\x9b"
                          "31m"),
            "C1 \\u{009b}31m");
  EXPECT_EQ(terminal_safe("abc\xe2\x80\xae"
                          "txt"),
            "abc\\u{202e}txt");
  EXPECT_EQ(terminal_safe("\xe2\x81\xa6x\xe2\x81\xa9"), "\\u{2066}x\\u{2069}");
  EXPECT_EQ(terminal_safe("bad \xff end"), "bad \\xff end");
  EXPECT_EQ(terminal_safe("cut \xe2\x80"), "cut \\xe2\\x80");
  EXPECT_EQ(terminal_safe("overlong \xc0\xaf"), "overlong \\xc0\\xaf");
  EXPECT_EQ(terminal_safe("line\nbreak\ttab"), "line\\x0abreak\\x09tab");
}

TEST(TerminalText, PrintableUtf8PassesUnchanged) {
  const std::string s =
      "Gang sweep \xe2\x80\x93 Stra\xc3\x9f"
      "e, 10\xc2\xb0, \xe6\xb8\xac\xe8\xa9\xa6 \xf0\x9f\x9a\x9c";
  EXPECT_EQ(terminal_safe(s), s);
  EXPECT_EQ(terminal_safe(""), "");
}
